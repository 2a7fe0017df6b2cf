#include "viewer/param_keys.h"

#include <algorithm>
#include <cmath>

namespace tubule::viewer {

void set_param_at(Param& p, double t, double value) {
  if (!p.animated()) {
    p.value = value;
    return;
  }
  std::vector<TrackKey> keys = p.track.keys();
  bool replaced = false;
  for (auto& k : keys)
    if (std::abs(k.t - t) <= kKeyTimeTolerance_s) {
      k.value = value;
      replaced = true;
    }
  if (!replaced) {
    auto it = std::upper_bound(keys.begin(), keys.end(), t, [](double tt, const TrackKey& k) { return tt < k.t; });
    keys.insert(it, TrackKey{t, value});
  }
  p.track = Track(std::move(keys), p.track.interp());
}

void key_param_at(Param& p, double t) {
  double v = p.at(t);
  if (!p.animated()) {
    p.track = Track({TrackKey{t, v}}, Interp::Linear);
    return;
  }
  set_param_at(p, t, v);
}

bool has_key_at(const Param& p, double t) {
  if (!p.animated()) return false;
  return std::any_of(p.track.keys().begin(), p.track.keys().end(),
                     [&](const TrackKey& k) { return std::abs(k.t - t) <= kKeyTimeTolerance_s; });
}

void remove_key_at(Param& p, double t) {
  if (!has_key_at(p, t)) return;
  double v = p.at(t);
  std::vector<TrackKey> keys;
  for (const auto& k : p.track.keys())
    if (std::abs(k.t - t) > kKeyTimeTolerance_s) keys.push_back(k);
  if (keys.empty()) {
    p = Param(v);
    return;
  }
  p.track = Track(std::move(keys), p.track.interp());
}

void make_constant(Param& p, double t) { p = Param(p.at(t)); }

}  // namespace tubule::viewer
