#include "fiber/network.h"

#include "core/error.h"
#include "core/parallel.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>

namespace tubule {
namespace {

constexpr double kUmToNm = 1000.0;
constexpr double kCheckSpacingNm = 100.0;  // intermediate points of a step tested against the compartment
constexpr double kFinalCheckNm = 10.0;     // spacing of the final check of each fiber

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

double envelope(double s_nm, double anchor_nm) {
  if (anchor_nm <= 0.0 || s_nm >= anchor_nm) return 1.0;
  double x = std::max(0.0, s_nm / anchor_nm);
  return x * x * (3.0 - 2.0 * x);
}

// Margin required at arc length s from the start: the spline margin (reached over its own length, so
// a seed close to a wall can still leave it) plus the motion displacement there.
double margin_at(const WalkSettings& w, double s_nm) {
  return std::min(w.margin_nm, s_nm) + w.motion_margin_nm * envelope(s_nm, w.anchor_length_nm);
}

Param scaled(const Param& p, double factor) {
  if (!p.animated()) return Param(p.value * factor);
  std::vector<TrackKey> keys = p.track.keys();
  for (TrackKey& k : keys) k.value *= factor;
  return Param(Track(std::move(keys), p.track.interp()));
}

std::string um_text(const DVec3& p) {
  return fmt::format("({:g}, {:g}, {:g}) um", p.x / kUmToNm, p.y / kUmToNm, p.z / kUmToNm);
}

struct FiberStart {
  DVec3 start_nm;
  DVec3 direction;
  WalkGuide guide;
};

FiberStart fiber_start(const OriginParams& origin, const Compartment& compartment, const WalkSettings& walk,
                       std::int64_t k, RandomStream& rng) {
  return std::visit(
      Overloaded{
          [&](const CentrosomeParams& c) {
            DVec3 centre = DVec3(c.x_um, c.y_um, c.z_um) * kUmToNm;
            // Radial directions; redraw the few that would start inside the nucleus or outside the cell.
            for (int attempt = 0; attempt < 256; ++attempt) {
              DVec3 dir = rng.unit_vector();
              DVec3 start = centre + c.radius_um * kUmToNm * dir;
              if (compartment.contains(start)) return FiberStart{start, dir, {}};
            }
            throw InputError({""}, fmt::format("'fibers.origin': no fiber can start on the centrosome's sphere of radius {} um "
                                               "around {}: it lies outside {}",
                                               c.radius_um, um_text(centre), compartment.describe()));
          },
          [&](const SpindleParams& s) {
            DVec3 a = DVec3(s.pole_a_x_um, s.pole_a_y_um, s.pole_a_z_um) * kUmToNm;
            DVec3 b = DVec3(s.pole_b_x_um, s.pole_b_y_um, s.pole_b_z_um) * kUmToNm;
            bool from_a = k % 2 == 0;
            DVec3 pole = from_a ? a : b, other = from_a ? b : a;
            DVec3 axis = glm::normalize(other - pole);
            DVec3 dir = sample_cap(axis, std::cos(deg_to_rad(s.spread_deg)), rng);
            WalkGuide g;
            g.steering = s.steering;
            if (rng.uniform() < s.to_pole_fraction) {
              g.kind = WalkGuide::Kind::Point;
              g.target_nm = other;
              g.capture_nm = walk.step_nm;
            } else {
              g.kind = WalkGuide::Kind::Plane;
              g.target_nm = 0.5 * (a + b);
              g.normal = axis;
            }
            return FiberStart{pole, dir, g};
          },
          [&](const SeedsParams& s) {
            const SeedPoint& p = s.seed[static_cast<std::size_t>(k) % s.seed.size()];
            DVec3 d(p.dx, p.dy, p.dz);
            DVec3 dir = glm::length(d) > 0.0 ? glm::normalize(d) : rng.unit_vector();
            return FiberStart{DVec3(p.x_um, p.y_um, p.z_um) * kUmToNm, dir, {}};
          },
      },
      origin);
}

void check_params(const FiberNetworkParams& p) {
  auto positive = [](double x, const char* key) {
    if (!(x > 0.0) || !std::isfinite(x))
      throw InputError({""}, fmt::format("'fibers.{}' = {} must be positive", key, x));
  };
  positive(p.persistence_length_um, "persistence_length_um");
  positive(p.step_um, "step_um");
  positive(p.max_length_um, "max_length_um");
  if (p.count < 0) throw InputError({""}, fmt::format("'fibers.count' = {} must not be negative", p.count));
  if (p.max_redraws < 1) throw InputError({""}, fmt::format("'fibers.max_redraws' = {} must be at least 1", p.max_redraws));
  if (p.max_backtracks < 0)
    throw InputError({""}, fmt::format("'fibers.max_backtracks' = {} must not be negative", p.max_backtracks));
  if (const auto* s = std::get_if<SpindleParams>(&p.origin)) {
    DVec3 a(s->pole_a_x_um, s->pole_a_y_um, s->pole_a_z_um), b(s->pole_b_x_um, s->pole_b_y_um, s->pole_b_z_um);
    if (glm::length(a - b) <= 0.0) throw InputError({""}, "'fibers.origin': the two spindle poles are at the same point");
  }
  if (const auto* s = std::get_if<SeedsParams>(&p.origin); s && s->seed.empty() && p.count > 0)
    throw InputError({""}, "'fibers.origin' of kind \"seeds\" needs at least one [[fibers.origin.seed]]");
}

}  // namespace

double cap_cos_half_angle(double step_nm, double persistence_length_nm) {
  return 2.0 * std::exp(-step_nm / persistence_length_nm) - 1.0;
}

DVec3 sample_cap(const DVec3& axis, double cos_half_angle, RandomStream& rng) {
  double c = std::clamp(cos_half_angle, -1.0, 1.0);
  double cos_t = 1.0 - rng.uniform() * (1.0 - c);  // uniform in [c, 1]: uniform by area on the cap
  double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  double phi = 2.0 * kPi * rng.uniform();
  // Orthonormal basis around the axis (Frisvad 2012, revised by Duff et al. 2017).
  double sign = std::copysign(1.0, axis.z);
  double a = -1.0 / (sign + axis.z), b = axis.x * axis.y * a;
  DVec3 u(1.0 + sign * axis.x * axis.x * a, sign * b, -sign * axis.x);
  DVec3 v(b, sign + axis.y * axis.y * a, -axis.y);
  return glm::normalize(cos_t * axis + sin_t * (std::cos(phi) * u + std::sin(phi) * v));
}

WalkResult random_walk(const Compartment& compartment, const DVec3& start_nm, const DVec3& direction,
                       const WalkSettings& w, RandomStream& rng, const WalkGuide& guide) {
  TUBULE_CHECK(w.step_nm > 0.0 && w.persistence_length_nm > 0.0 && w.max_redraws >= 1);
  const double b = w.step_nm;
  const double cos_alpha = cap_cos_half_angle(b, w.persistence_length_nm);
  const auto steps = std::max<std::int64_t>(1, std::llround(w.length_nm / b));
  const int sub = std::max(1, static_cast<int>(std::ceil(b / kCheckSpacingNm)));
  const std::int64_t half = w.max_redraws / 2;

  WalkResult out;
  std::vector<DVec3>& pts = out.points_nm;
  std::vector<DVec3> dirs;
  pts.reserve(static_cast<std::size_t>(steps) + 1);
  pts.push_back(start_nm);
  dirs.push_back(glm::normalize(direction));

  while (static_cast<std::int64_t>(pts.size()) - 1 < steps) {
    const DVec3 p = pts.back();
    if (pts.size() > 1) {
      if (guide.kind == WalkGuide::Kind::Point && glm::length(guide.target_nm - p) < guide.capture_nm) break;
      if (guide.kind == WalkGuide::Kind::Plane && glm::dot(p - guide.target_nm, guide.normal) >= 0.0) break;
    }
    DVec3 axis = dirs.back();
    if (guide.kind != WalkGuide::Kind::None && guide.steering > 0.0) {
      DVec3 desired = guide.kind == WalkGuide::Kind::Point ? guide.target_nm - p : guide.normal;
      double len = glm::length(desired);
      if (len > 0.0) {
        DVec3 steered = axis + guide.steering * desired / len;
        if (glm::length(steered) > 1e-9) axis = glm::normalize(steered);
      }
    }
    const double s0 = b * static_cast<double>(pts.size() - 1);
    bool found = false;
    for (std::int64_t r = 0; r < w.max_redraws && !found; ++r) {
      double c = cos_alpha;
      if (r >= half && cos_alpha > 0.0) {  // widen towards a hemisphere: deflection by the wall
        double f = static_cast<double>(r - half + 1) / static_cast<double>(w.max_redraws - half);
        c = cos_alpha * (1.0 - f);
      }
      DVec3 d = sample_cap(axis, c, rng);
      DVec3 q = p + b * d;
      bool ok = true;
      for (int j = 1; j <= sub && ok; ++j) {
        double f = static_cast<double>(j) / sub;
        ok = compartment.contains(p + f * (q - p), margin_at(w, s0 + f * b));
      }
      if (ok) {
        pts.push_back(q);
        dirs.push_back(d);
        found = true;
      }
    }
    if (found) continue;
    if (out.backtracks >= w.max_backtracks || pts.size() == 1) {
      out.stopped_early = true;
      break;
    }
    pts.pop_back();
    dirs.pop_back();
    ++out.backtracks;
  }
  return out;
}

std::vector<OriginPoint> origin_points(const OriginParams& origin) {
  std::vector<OriginPoint> out;
  std::visit(Overloaded{
                 [&](const CentrosomeParams& c) {
                   out.push_back({"origin.x_um", DVec3(c.x_um, c.y_um, c.z_um) * kUmToNm});
                 },
                 [&](const SpindleParams& s) {
                   out.push_back({"origin.pole_a_x_um", DVec3(s.pole_a_x_um, s.pole_a_y_um, s.pole_a_z_um) * kUmToNm});
                   out.push_back({"origin.pole_b_x_um", DVec3(s.pole_b_x_um, s.pole_b_y_um, s.pole_b_z_um) * kUmToNm});
                 },
                 [&](const SeedsParams& s) {
                   for (std::size_t i = 0; i < s.seed.size(); ++i) {
                     const SeedPoint& p = s.seed[i];
                     out.push_back({fmt::format("origin.seed[{}].x_um", i), DVec3(p.x_um, p.y_um, p.z_um) * kUmToNm});
                   }
                 },
             },
             origin);
  return out;
}

FiberNetwork build_fiber_network(const FiberNetworkParams& params, Compartment compartment, std::uint64_t seed) {
  check_params(params);
  for (const OriginPoint& o : origin_points(params.origin)) {
    if (!compartment.contains(o.position_nm))
      throw InputError({""}, fmt::format("'fibers.{}': the origin at {} is outside the compartment, {}", o.key,
                                         um_text(o.position_nm), compartment.describe()));
  }
  FiberNetwork net;
  net.compartment = std::move(compartment);
  const Compartment& comp = net.compartment;

  FiberMotion motion;
  motion.amplitude_nm = scaled(params.motion.amplitude_um, kUmToNm);
  motion.frequency_per_um = params.motion.frequency_per_um;
  motion.frequency_per_s = params.motion.frequency_per_s;
  motion.anchor_length_um = params.motion.anchor_length_um;

  WalkSettings walk;
  walk.step_nm = params.step_um * kUmToNm;
  walk.persistence_length_nm = params.persistence_length_um * kUmToNm;
  walk.length_nm = params.max_length_um * kUmToNm;
  walk.max_redraws = params.max_redraws;
  walk.max_backtracks = params.max_backtracks;
  walk.margin_nm = comp.bounded() ? 0.25 * walk.step_nm : 0.0;
  double peak = std::max(std::abs(motion.amplitude_nm.min_value()), std::abs(motion.amplitude_nm.max_value()));
  walk.motion_margin_nm = comp.bounded() ? std::sqrt(2.0) * peak : 0.0;  // two noise channels, each |n| <= 1
  walk.anchor_length_nm = motion.anchor_length_um * kUmToNm;

  auto n = static_cast<std::size_t>(params.count);
  std::vector<std::optional<Fiber>> fibers(n);
  std::vector<std::vector<std::string>> notes(n);
  std::vector<std::exception_ptr> failures(n);
  parallel_for(n, 1, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) try {
      RandomStream rng(seed, kFiberNetworkObject, k, Purpose::FiberWalk);
      FiberStart st = fiber_start(params.origin, comp, walk, static_cast<std::int64_t>(k), rng);
      WalkResult wr = random_walk(comp, st.start_nm, st.direction, walk, rng, st.guide);
      std::vector<DVec3> pts = std::move(wr.points_nm);
      double walked_um = params.step_um * static_cast<double>(pts.size() - 1);
      if (wr.stopped_early) {
        notes[k].push_back(fmt::format("fiber {} stopped early at {:.1f} of {:g} um near {}: no step stays inside {} "
                                       "after {} redraws and {} backtracks",
                                       k, walked_um, params.max_length_um, um_text(pts.back()), comp.describe(),
                                       params.max_redraws, wr.backtracks));
      }
      // Final check of the spline. Where it leaves the compartment (it overshoots the polyline at sharp
      // deflections by a wall), the polyline around that place is refined by its midpoints, which
      // pulls the spline onto the polyline, whose steps were checked; after a few refinements, cut
      // back before the first point outside.
      int refinements = 0;
      while (pts.size() >= 2) {
        Fiber f = Fiber::through_points(pts);
        double bad = -1.0;
        if (comp.bounded()) {
          auto checks = static_cast<std::int64_t>(std::ceil(f.length_nm() / kFinalCheckNm));
          for (std::int64_t i = 0; i <= checks && bad < 0.0; ++i) {
            double s = std::min(f.length_nm(), kFinalCheckNm * static_cast<double>(i));
            double m = walk.motion_margin_nm * envelope(s, walk.anchor_length_nm);
            if (!comp.contains(f.sample(s).position_nm, m)) bad = s;
          }
        }
        if (bad < 0.0) {
          f.id = static_cast<std::int64_t>(k);
          FiberMotion fm = motion;
          fm.key = stream_key(seed, kFiberNetworkObject, k, Purpose::FiberMotion);
          f.set_motion(fm);
          fibers[k] = std::move(f);
          break;
        }
        const std::vector<double>& cs = f.control_point_s_nm();
        if (refinements < 6) {
          ++refinements;
          std::size_t seg = 0;
          while (seg + 2 < cs.size() && cs[seg + 1] < bad) ++seg;
          std::size_t first = seg > 0 ? seg - 1 : 0, last = std::min(seg + 1, pts.size() - 2);
          std::vector<DVec3> refined(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(first));
          for (std::size_t i = first; i <= last; ++i) {
            refined.push_back(pts[i]);
            refined.push_back(0.5 * (pts[i] + pts[i + 1]));
          }
          refined.insert(refined.end(), pts.begin() + static_cast<std::ptrdiff_t>(last + 1), pts.end());
          pts = std::move(refined);
          continue;
        }
        std::size_t keep = 0;
        while (keep < cs.size() && cs[keep] < bad - walk.step_nm) ++keep;
        keep = std::min(keep, pts.size() - 1);  // always drop at least one point
        notes[k].push_back(fmt::format("fiber {} cut back from {:.1f} to about {:.1f} um: its curve left {} at s = {:.2f} um",
                                       k, f.length_nm() / kUmToNm, keep > 0 ? cs[keep - 1] / kUmToNm : 0.0,
                                       comp.describe(), bad / kUmToNm));
        pts.resize(keep);
      }
      if (!fibers[k]) notes[k].push_back(fmt::format("fiber {} has no room to grow from {} and was left out", k,
                                                     um_text(st.start_nm)));
    } catch (...) {
      failures[k] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : failures)
    if (e) std::rethrow_exception(e);
  for (std::size_t k = 0; k < n; ++k) {
    if (fibers[k]) net.fibers.push_back(std::move(*fibers[k]));
    for (std::string& s : notes[k]) net.warnings.push_back(std::move(s));
  }
  return net;
}

}  // namespace tubule
