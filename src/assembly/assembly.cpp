#include "assembly/assembly.h"

#include "core/noise.h"
#include "core/random.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tubule {
namespace {

// Golden angle for the Fibonacci sphere (Gonzalez 2010): near-uniform points on a sphere.
constexpr double kGoldenAngle = 2.39996322972865332;

// A small rotation from a rotation vector (axis * angle).
Quat rotation_from_vector(const Vec3& r) {
  float a = glm::length(r);
  if (a < 1e-12f) return Quat(1, 0, 0, 0);
  return axis_angle(r / a, a);
}

}  // namespace

ScatterState::ScatterState(ScatterStateParams params, std::uint64_t seed_, std::uint64_t object_, std::uint32_t count)
    : p(std::move(params)), seed(seed_), object(object_) {
  auto b = std::make_shared<std::vector<Transform>>(count);
  for (std::uint32_t m = 0; m < count; ++m) {
    RandomStream rng(seed, object, m, Purpose::Scatter);
    Vec3 u(static_cast<float>(rng.uniform(-1.0, 1.0)), static_cast<float>(rng.uniform(-1.0, 1.0)),
           static_cast<float>(rng.uniform(-1.0, 1.0)));
    (*b)[m] = {u, rng.rotation()};
  }
  base = std::move(b);
}

Transform ScatterState::operator()(std::uint32_t m, double t) const {
  const Transform& b = (*base)[m];
  Vec3 position = static_cast<float>(p.extent_nm.at(t)) * b.position;
  Quat rot = b.rotation;
  double amp = p.brownian_nm.at(t);
  double tumble = deg_to_rad(p.tumble_deg.at(t));
  if (amp == 0.0 && tumble == 0.0) return {position, rot};
  std::uint64_t key = stream_key(seed, object, m, Purpose::Brownian);
  // Noise phase is the integral of the frequency, so a keyframed frequency never runs time backwards.
  double phase = p.brownian_hz.integral_to(std::max(0.0, t));
  if (amp != 0.0) position += static_cast<float>(amp) * vector_noise_1d(key, phase);
  if (tumble != 0.0) rot = rotation_from_vector(static_cast<float>(tumble) * vector_noise_1d(splitmix64(key), phase)) * rot;
  return {position, rot};
}

SphereState::SphereState(SphereStateParams params, std::uint32_t count) : p(std::move(params)) {
  auto u = std::make_shared<std::vector<Transform>>(count);
  for (std::uint32_t m = 0; m < count; ++m) {
    double z = 1.0 - (2.0 * m + 1.0) / static_cast<double>(count);
    double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    double phi = kGoldenAngle * m;
    Vec3 n(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)), static_cast<float>(z));
    (*u)[m] = {n, rotation_between(Vec3(0, 0, 1), n)};
  }
  unit = std::move(u);
}

Transform SphereState::rest(std::uint32_t m, double radius) const {
  const Transform& u = (*unit)[m];
  return {static_cast<float>(radius) * u.position, u.rotation};
}

Transform SphereState::operator()(std::uint32_t m, double t) const {
  Transform x = rest(m, p.radius_nm.at(t));
  if (!p.spin_deg_per_s.animated() && p.spin_deg_per_s.value == 0.0) return x;
  double angle = deg_to_rad(p.spin_deg_per_s.integral_to(std::max(0.0, t)));
  Transform spin{Vec3(0.0f), axis_angle(Vec3(0, 0, 1), static_cast<float>(angle))};
  return spin * x;
}

Transform PillarTransition::operator()(const Transform& x, std::uint32_t m, float i) const {
  // Plateau weight: drawn into the pillar over the first kRampIn of the way, out over the last kRampOut.
  float w = smoothstep01(i / kRampIn) * smoothstep01((1.0f - i) / kRampOut);
  RandomStream rng(key + m);
  double rr = radius_nm * std::sqrt(rng.uniform());  // uniform over the pillar's disc
  double phi = rng.uniform(0.0, 2.0 * kPi);
  Vec3 axis_point(static_cast<float>(rr * std::cos(phi)), static_cast<float>(rr * std::sin(phi)),
                  base_z + (target_z[m] - base_z) * i);
  return {x.position + w * (axis_point - x.position), x.rotation};
}

AssemblyModel build_assembly(const AssemblyParams& params, std::uint64_t seed, std::uint64_t object) {
  TUBULE_CHECK(params.states.size() >= 2);
  TUBULE_CHECK_EQ(params.transitions.size() + 1, params.states.size());
  AssemblyModel model;
  model.molecule_radius_nm = params.molecule_radius_nm;
  auto& seq = model.sequence;
  seq.count = static_cast<std::uint32_t>(params.count);
  for (const StateParams& sp : params.states) {
    if (const auto* s = std::get_if<ScatterStateParams>(&sp)) {
      seq.states.emplace_back(ScatterState(*s, seed, object, seq.count));
    } else {
      seq.states.emplace_back(SphereState(std::get<SphereStateParams>(sp), seq.count));
    }
  }
  for (std::size_t n = 0; n < params.transitions.size(); ++n) {
    const TransitionParams& tp = params.transitions[n];
    const AssemblyState& target = seq.states[n + 1];
    std::vector<float> target_z(seq.count);
    for (std::uint32_t m = 0; m < seq.count; ++m) target_z[m] = detail::call_state(target, m, tp.end_s).position.z;

    Transition<AssemblyTransition> tr;
    tr.easing = tp.easing;
    tr.timing.resize(seq.count);
    double window = std::max(0.0, tp.end_s - tp.travel_s - tp.start_s);
    std::vector<std::uint32_t> rank(seq.count);
    if (tp.order == StagingOrder::BottomUp) {
      std::vector<std::uint32_t> by_height(seq.count);
      std::iota(by_height.begin(), by_height.end(), 0u);
      std::stable_sort(by_height.begin(), by_height.end(),
                       [&](std::uint32_t a, std::uint32_t b) { return target_z[a] < target_z[b]; });
      for (std::uint32_t r = 0; r < seq.count; ++r) rank[by_height[r]] = r;
    }
    for (std::uint32_t m = 0; m < seq.count; ++m) {
      InstanceTiming& it = tr.timing[m];
      switch (tp.order) {
        case StagingOrder::Together:
          it = {tp.start_s, tp.end_s};
          break;
        case StagingOrder::Random: {
          RandomStream rng(seed, object * 1000 + n, m, Purpose::Timing);
          it.t0 = tp.start_s + rng.uniform() * window;
          it.t1 = it.t0 + tp.travel_s;
          break;
        }
        case StagingOrder::BottomUp: {
          double u = seq.count > 1 ? static_cast<double>(rank[m]) / (seq.count - 1) : 0.0;
          it.t0 = tp.start_s + u * window;
          it.t1 = it.t0 + tp.travel_s;
          break;
        }
      }
    }
    if (tp.path == TransitionPath::Pillar) {
      PillarTransition pillar;
      float lowest = *std::min_element(target_z.begin(), target_z.end());
      pillar.base_z = lowest - static_cast<float>(tp.pillar_length_nm);
      pillar.radius_nm = static_cast<float>(tp.pillar_radius_nm);
      pillar.key = stream_key(seed, object * 1000 + n, 0, Purpose::Transition);
      pillar.target_z = std::move(target_z);
      tr.idtf = std::move(pillar);
    }
    seq.transitions.push_back(std::move(tr));
  }
  seq.check();
  return model;
}

void evaluate_assembly(const AssemblyModel& model, double t, Frame& out) {
  out.resize(model.sequence.count);
  out.time_s = t;
  model.sequence.evaluate_into(t, out);
  std::fill(out.template_id.begin(), out.template_id.end(), std::uint16_t{0});
  std::fill(out.nucleotide.begin(), out.nucleotide.end(), Nucleotide::None);
  std::fill(out.subunit.begin(), out.subunit.end(), Subunit::None);
}

}  // namespace tubule
