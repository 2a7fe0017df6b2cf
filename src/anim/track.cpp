#include "anim/track.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>

namespace tubule {

std::string_view interp_name(Interp interp) {
  switch (interp) {
    case Interp::Linear: return "linear";
    case Interp::Smooth: return "smooth";
    case Interp::Step: return "step";
  }
  return "linear";
}

Track::Track(std::vector<TrackKey> keys, Interp interp) : keys_(std::move(keys)), interp_(interp) {
  for (std::size_t k = 1; k < keys_.size(); ++k) TUBULE_CHECK_LE(keys_[k - 1].t, keys_[k].t);
  if (interp_ != Interp::Smooth || keys_.size() < 2) return;
  // Fritsch-Carlson monotone tangents.
  std::size_t n = keys_.size();
  std::vector<double> delta(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    double dt = keys_[k + 1].t - keys_[k].t;
    delta[k] = dt > 0 ? (keys_[k + 1].value - keys_[k].value) / dt : 0.0;
  }
  slopes_.assign(n, 0.0);
  slopes_[0] = delta[0];
  slopes_[n - 1] = delta[n - 2];
  for (std::size_t k = 1; k + 1 < n; ++k) {
    slopes_[k] = (delta[k - 1] * delta[k] <= 0) ? 0.0 : 0.5 * (delta[k - 1] + delta[k]);
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (delta[k] == 0.0) {
      slopes_[k] = slopes_[k + 1] = 0.0;
      continue;
    }
    double a = slopes_[k] / delta[k], b = slopes_[k + 1] / delta[k];
    double s = a * a + b * b;
    if (s > 9.0) {
      double tau = 3.0 / std::sqrt(s);
      slopes_[k] = tau * a * delta[k];
      slopes_[k + 1] = tau * b * delta[k];
    }
  }
}

double Track::at(double t) const {
  if (keys_.empty()) return 0.0;
  if (t <= keys_.front().t) return keys_.front().value;
  if (t >= keys_.back().t) return keys_.back().value;
  // First key with time > t; the segment is [k-1, k].
  auto it = std::upper_bound(keys_.begin(), keys_.end(), t, [](double x, const TrackKey& k) { return x < k.t; });
  std::size_t k = static_cast<std::size_t>(it - keys_.begin());
  const TrackKey& a = keys_[k - 1];
  const TrackKey& b = keys_[k];
  double dt = b.t - a.t;
  if (interp_ == Interp::Step || dt <= 0.0) return a.value;
  double u = (t - a.t) / dt;
  if (interp_ == Interp::Linear) return a.value + (b.value - a.value) * u;
  // Cubic Hermite basis.
  double u2 = u * u, u3 = u2 * u;
  double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  return h00 * a.value + h10 * dt * slopes_[k - 1] + h01 * b.value + h11 * dt * slopes_[k];
}

double Track::integral(double a, double b) const {
  if (keys_.empty() || !(b > a)) return 0.0;
  std::vector<double> cuts{a};
  for (const auto& k : keys_)
    if (k.t > a && k.t < b) cuts.push_back(k.t);
  cuts.push_back(b);
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    double u = cuts[k], v = cuts[k + 1], mid = 0.5 * (u + v);
    if (interp_ == Interp::Step) {
      sum += (v - u) * at(mid);
    } else {
      sum += (v - u) / 6.0 * (at(u) + 4.0 * at(mid) + at(v));
    }
  }
  return sum;
}

double Param::min_value() const {
  if (!animated()) return value;
  double m = track.keys().front().value;
  for (const auto& k : track.keys()) m = std::min(m, k.value);
  return m;
}

double Param::max_value() const {
  if (!animated()) return value;
  double m = track.keys().front().value;
  for (const auto& k : track.keys()) m = std::max(m, k.value);
  return m;
}

bool Param::operator==(const Param& o) const {
  if (animated() != o.animated()) return false;
  if (!animated()) return value == o.value;
  if (track.interp() != o.track.interp() || track.keys().size() != o.track.keys().size()) return false;
  for (std::size_t k = 0; k < track.keys().size(); ++k) {
    if (track.keys()[k].t != o.track.keys()[k].t || track.keys()[k].value != o.track.keys()[k].value) return false;
  }
  return true;
}

}  // namespace tubule
