#include "dna/dna.h"

#include "core/noise.h"
#include "core/random.h"

#include <algorithm>
#include <cmath>

namespace tubule {
namespace {

// Opening of a G-C step relative to an A-T step: three hydrogen bonds against two.
constexpr float kGcOpening = 2.0f / 3.0f;

bool is_gc(bdna::Group g) { return g == bdna::Group::Guanine || g == bdna::Group::Cytosine; }

// Rotation of `angle` about +z.
Quat rot_z(double angle) {
  return Quat(static_cast<float>(std::cos(0.5 * angle)), 0.0f, 0.0f, static_cast<float>(std::sin(0.5 * angle)));
}

// The path's frame at arc length s (helix +z = tangent, +x = RMF normal); straight on beyond the ends.
void path_frame(const Fiber& path, double s, DVec3& position, glm::dmat3& basis) {
  double len = path.length_nm();
  double sc = std::clamp(s, 0.0, len);
  FiberSample f = path.sample(sc);
  position = f.position_nm + (s - sc) * DVec3(f.tangent);
  basis = glm::dmat3(DVec3(f.normal), DVec3(f.binormal), DVec3(f.tangent));
}

}  // namespace

double dna_twist_rad(const DnaParams& p) { return 2.0 * kPi / p.bp_per_turn; }

double dna_ladder_rise_nm(const DnaParams& p) {
  if (p.ladder_rise_nm > 0.0) return p.ladder_rise_nm;
  double chord = 2.0 * bdna::kPhosphorusRadiusNm * std::sin(0.5 * dna_twist_rad(p));
  return std::sqrt(p.rise_nm * p.rise_nm + chord * chord);
}

std::vector<bdna::Group> dna_sequence(const DnaParams& p, std::uint64_t seed, std::uint64_t object) {
  static constexpr bdna::Group kBases[] = {bdna::Group::Adenine, bdna::Group::Cytosine, bdna::Group::Guanine,
                                           bdna::Group::Thymine};
  std::vector<bdna::Group> out(static_cast<std::size_t>(p.base_pairs));
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (!p.sequence.empty()) {
      out[k] = bdna::base_group(p.sequence[k % p.sequence.size()]);
    } else {
      RandomStream rng(seed, object, k, Purpose::Generic);
      out[k] = kBases[rng.below(4)];
    }
  }
  return out;
}

Transform DnaWoundStep::operator()(std::uint32_t m, double t) const {
  double twist = twist_rad;
  if (noise_deg.animated() || noise_deg.value != 0.0)
    twist += deg_to_rad(noise_deg.at(t)) * value_noise_1d(key + m, t * noise_hz, NoiseInterp::Smooth);
  return {Vec3(0.0f, 0.0f, static_cast<float>(rise_nm)), rot_z(twist)};
}

DnaModel build_dna(const DnaParams& p, std::uint64_t seed, std::uint64_t object) {
  TUBULE_CHECK(p.base_pairs >= 2);
  DnaModel model;
  model.bases = dna_sequence(p, seed, object);
  const auto n = static_cast<std::uint32_t>(p.base_pairs);
  const std::uint32_t steps = n - 1;
  const double twist = dna_twist_rad(p);
  const double wound_length = steps * p.rise_nm;

  if (p.point.size() >= 2) {
    std::vector<DVec3> pts;
    for (const DnaPoint& q : p.point) pts.emplace_back(q.x_nm, q.y_nm, q.z_nm);
    model.path = Fiber::through_points(std::move(pts));
  } else {
    model.path = Fiber::straight(DVec3(0.0, 0.0, -0.5 * wound_length), DVec3(0.0, 0.0, 1.0), wound_length);
  }

  const bool from_end = p.unwind.direction == UnwindDirection::FromEnd;
  model.anchor = from_end ? n - 1 : 0;
  model.anchor_s_nm = model.anchor * p.rise_nm;
  model.anchor_angle_rad = deg_to_rad(p.phase_deg) + model.anchor * twist;

  auto& seq = model.steps;
  seq.count = steps;
  DnaWoundStep wound;
  wound.rise_nm = p.rise_nm;
  wound.twist_rad = twist;
  wound.noise_deg = p.twist_noise_deg;
  wound.noise_hz = p.twist_noise_hz;
  wound.key = stream_key(seed, object, 0, Purpose::Brownian);
  seq.states.emplace_back(wound);
  seq.states.emplace_back(DnaLadderStep{dna_ladder_rise_nm(p)});

  Transition<DnaOpeningTransition> tr;
  tr.easing = p.unwind.easing;
  tr.timing.resize(steps);
  tr.idtf.opening_nm.resize(steps);
  const double window = std::max(0.0, p.unwind.end_s - p.unwind.travel_s - p.unwind.start_s);
  for (std::uint32_t m = 0; m < steps; ++m) {
    double u = steps > 1 ? static_cast<double>(m) / (steps - 1) : 0.0;
    if (from_end) u = 1.0 - u;
    InstanceTiming& it = tr.timing[m];
    it.t0 = p.unwind.start_s + u * window;
    it.t1 = it.t0 + p.unwind.travel_s;
    float w = 0.5f * ((is_gc(model.bases[m]) ? kGcOpening : 1.0f) + (is_gc(model.bases[m + 1]) ? kGcOpening : 1.0f));
    tr.idtf.opening_nm[m] = static_cast<float>(p.unwind.opening_nm) * w;
  }
  seq.transitions.push_back(std::move(tr));
  seq.check();
  return model;
}

namespace {

// Arc length and rotation angle of every base pair at time t, and each base pair's phase.
void chain(const DnaModel& model, double t, std::vector<double>& s, std::vector<double>& angle,
           std::vector<Phase>* phase) {
  const std::uint32_t n = model.base_pairs(), steps = n - 1;
  std::vector<double> dz(steps), da(steps);
  std::vector<Phase> step_phase(steps);
  parallel_for(steps, 4096, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      InstanceSample x = model.steps.evaluate(static_cast<std::uint32_t>(k), t);
      dz[k] = x.x.position.z;
      // The step is a rotation about +z: its angle, in (-pi, pi].
      double a = 2.0 * std::atan2(static_cast<double>(x.x.rotation.z), static_cast<double>(x.x.rotation.w));
      if (a > kPi) a -= 2.0 * kPi;
      if (a <= -kPi) a += 2.0 * kPi;
      da[k] = a;
      step_phase[k] = model.steps.phase(x);
    }
  });
  s.assign(n, 0.0);
  angle.assign(n, 0.0);
  const std::uint32_t a = model.anchor;
  s[a] = model.anchor_s_nm;
  angle[a] = model.anchor_angle_rad;
  for (std::uint32_t k = a + 1; k < n; ++k) s[k] = s[k - 1] + dz[k - 1], angle[k] = angle[k - 1] + da[k - 1];
  for (std::uint32_t k = a; k-- > 0;) s[k] = s[k + 1] - dz[k], angle[k] = angle[k + 1] - da[k];
  if (phase) {
    phase->resize(n);
    for (std::uint32_t k = 0; k < n; ++k) (*phase)[k] = step_phase[std::min(k, steps - 1)];
  }
}

Transform base_pair_frame(const DnaModel& model, double s, double angle) {
  DVec3 origin;
  glm::dmat3 basis;
  path_frame(model.path, s, origin, basis);
  Quat frame = glm::normalize(glm::quat_cast(glm::mat3(basis)));
  return {Vec3(origin), frame * rot_z(angle)};
}

}  // namespace

std::vector<Transform> dna_base_pair_frames(const DnaModel& model, double t) {
  std::vector<double> s, angle;
  chain(model, t, s, angle, nullptr);
  std::vector<Transform> out(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) out[k] = base_pair_frame(model, s[k], angle[k]);
  return out;
}

void evaluate_dna(const DnaModel& model, double t, Frame& out) {
  const std::uint32_t n = model.base_pairs();
  std::vector<double> s, angle;
  std::vector<Phase> phase;
  chain(model, t, s, angle, &phase);
  out.resize(static_cast<std::size_t>(n) * kDnaInstancesPerBasePair);
  out.time_s = t;
  Vec3 centroids[bdna::kGroupCount];
  for (int g = 0; g < bdna::kGroupCount; ++g) centroids[g] = bdna::centroid(static_cast<bdna::Group>(g));
  const Quat dyad = bdna::dyad();
  parallel_for(n, 1024, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      Transform bp = base_pair_frame(model, s[k], angle[k]);
      for (int strand = 0; strand < 2; ++strand) {
        bdna::Group base = strand == 0 ? model.bases[k] : bdna::complement(model.bases[k]);
        const bdna::Group groups[3] = {bdna::Group::Phosphate, bdna::Group::Sugar, base};
        for (int g = 0; g < 3; ++g) {
          std::size_t i = k * kDnaInstancesPerBasePair + 3 * strand + g;
          // The group's template is centred on its strand I centroid; strand II is the dyad image.
          Transform local{centroids[static_cast<int>(groups[g])], Quat(1, 0, 0, 0)};
          if (strand == 1) local = Transform{Vec3(0.0f), dyad} * local;
          out.set_transform(i, bp * local);
          out.template_id[i] = static_cast<std::uint16_t>(groups[g]);
          out.phase[i] = phase[k];
          out.nucleotide[i] = Nucleotide::None;
          out.subunit[i] = Subunit::None;
          out.mt[i] = -1;
          out.pf[i] = strand;
          out.row[i] = static_cast<std::int32_t>(k);
        }
      }
    }
  });
}

}  // namespace tubule
