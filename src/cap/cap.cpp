#include "cap/cap.h"

#include "core/error.h"
#include "core/noise.h"
#include "core/parallel.h"
#include "core/random.h"
#include "core/stream_copy.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>

namespace tubule {

CapFrameParams cap_frame_params(const CapParams& p, double t, double dimer_length_nm) {
  CapFrameParams f{};
  f.cap_nm = static_cast<float>(std::max(1e-3, p.cap_length_nm.at(t)));
  f.cloud_nm = static_cast<float>(std::max(0.0, p.free_cloud_length_nm.at(t)));
  f.join_nm = static_cast<float>(std::max(1e-3, p.join_length_nm.at(t)));
  f.free_disp_nm = static_cast<float>(p.free_displacement_nm.at(t));
  f.free_rot_rad = static_cast<float>(deg_to_rad(p.free_rotation_deg.at(t)));
  f.bend_rad = static_cast<float>(deg_to_rad(p.sheet_bend_deg.at(t)));
  f.flap_rad = static_cast<float>(deg_to_rad(p.sheet_flap_deg.at(t)));
  f.sheet_spacing_nm = static_cast<float>(p.sheet_pf_spacing_nm.at(t));
  f.zip_fraction = static_cast<float>(std::clamp(p.zip_fraction.at(t), 1e-3, 1.0));
  f.peel_rad_per_nm = static_cast<float>(deg_to_rad(p.peel_curvature_deg_per_dimer.at(t)) / dimer_length_nm);
  f.break_nm = static_cast<float>(std::max(0.0, p.peel_break_dimers.at(t)) * dimer_length_nm);
  f.hydrolysis.gtp_cap_length_nm = std::max(0.0, p.gtp_cap_length_nm.at(t));
  f.hydrolysis.hydrolysis_region_nm = std::max(1e-9, p.hydrolysis_region_nm.at(t));
  f.free_noise_per_nm = static_cast<float>(std::max(0.0, p.free_noise_per_nm.at(t)));
  f.free_noise_phase = p.free_noise_hz.integral_to(t);
  f.flap_phase = p.sheet_flap_hz.integral_to(t);
  f.cap_per_growth_nm = static_cast<float>(std::max(0.0, p.cap_length_per_growth_nm.at(t)));
  return f;
}

CapMicrotubule build_cap_microtubule(std::int32_t id, Fiber fiber, MicrotubuleLattice lattice, const LatticeNoise& noise,
                                     LengthTrack length, const CapParams& params, std::uint64_t seed,
                                     RestTransforms rest) {
  CapMicrotubule mt;
  mt.id = id;
  mt.fiber = std::move(fiber);
  mt.lattice = std::move(lattice);
  mt.length = std::move(length);
  mt.blend = ShapeBlend(mt.length, params.transition_s);
  mt.key = stream_key(seed, 0x43415000u /* "CAP" */, static_cast<std::uint64_t>(id), Purpose::Cap);
  static std::atomic<std::uint64_t> builds{0};
  mt.serial = ++builds;
  const MicrotubuleLattice& lat = mt.lattice;
  std::size_t n = 2 * lat.size();
  mt.frames = FiberFrames(mt.fiber);
  const bool on_demand = rest == RestTransforms::ComputeWhereCheap && mt.fiber.is_straight() && !noise.active();
  if (!on_demand)
    for (auto* v : {&mt.px, &mt.py, &mt.pz, &mt.qw, &mt.qx, &mt.qy, &mt.qz, &mt.s_nm}) v->resize(n);
  parallel_for(on_demand ? 0 : lat.size(), 2048, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      for (int m = 0; m < 2; ++m) {
        Subunit which = m == 0 ? Subunit::Alpha : Subunit::Beta;
        Transform x = place_monomer(lat, mt.fiber, mt.frames, noise, k, which);
        std::size_t o = 2 * k + static_cast<std::size_t>(m);
        mt.px[o] = x.position.x;
        mt.py[o] = x.position.y;
        mt.pz[o] = x.position.z;
        mt.qw[o] = x.rotation.w;
        mt.qx[o] = x.rotation.x;
        mt.qy[o] = x.rotation.y;
        mt.qz[o] = x.rotation.z;
        mt.s_nm[o] = static_cast<float>(lat.monomer_s(k, which));
      }
    }
  });
  int rows = lat.max_rows();
  mt.row_min_s.assign(static_cast<std::size_t>(rows), 0.0f);
  mt.row_max_s.assign(static_cast<std::size_t>(rows), 0.0f);
  for (int r = 0; r < rows; ++r) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (std::size_t k = lat.first_slot(r); k < lat.first_slot(r + 1); ++k) {
      lo = std::min(lo, lat.s_nm()[k]);
      hi = std::max(hi, lat.s_nm()[k]);
    }
    mt.row_min_s[static_cast<std::size_t>(r)] = lo;
    mt.row_max_s[static_cast<std::size_t>(r)] = hi;
  }
  // Running extrema, so both are monotone in the row index and binary searches are exact.
  for (int r = 1; r < rows; ++r)
    mt.row_max_s[static_cast<std::size_t>(r)] = std::max(mt.row_max_s[static_cast<std::size_t>(r)], mt.row_max_s[static_cast<std::size_t>(r - 1)]);
  for (int r = rows - 2; r >= 0; --r)
    mt.row_min_s[static_cast<std::size_t>(r)] = std::min(mt.row_min_s[static_cast<std::size_t>(r)], mt.row_min_s[static_cast<std::size_t>(r + 1)]);
  return mt;
}

namespace {

// Everything about one microtubule at one time.
struct MtFrame {
  double tip_nm = 0.0;         // L(t), clamped to the lattice
  float blend = 0.0f;          // 0 growing shape, 1 shrinking shape
  bool shrinking_end = false;  // the end has lost its GTP cap
  float bend_rad = 0.0f;       // sheet bend with the flapping at this time
  CapFrameParams p{};
  double t = 0.0;
  std::vector<Vec3> motion;  // fiber displacement at s = k * motion_step_nm
  // A fiber with keyed shapes (a simulated fiber, fiber.h FiberShapeKeys) turns far more than the motion
  // noise bends it: per node also the turn of its frame from rest, and the rest axis, so the lattice's
  // cross-sections turn with the fiber (empty otherwise: the noise's displacement alone).
  std::vector<Quat> turn;
  std::vector<Vec3> axis;
  std::size_t bulk_rows = 0;  // rows [0, bulk_rows) are wholly assembled
  std::size_t end_rows = 0;   // rows [end_rows, ...) are wholly beyond the free cloud
  // The growing sheet per protofilament, in the monomer's rest frame (sheet_shape): the flat sheet's
  // offset from the slot at the hinge, the bent protofilament direction, and the slot-to-sheet turn.
  struct SheetPf {
    Vec3 offset, bent_axis;
    Quat turn;
  };
  std::vector<SheetPf> sheet;
};

// The sheet of sheet_shape, per protofilament p at this frame's bend. In the slot's frame (x radial,
// y lateral, z axial): the protofilament turns by -phi_p about z to lie flat at azimuth phi_p from the
// sheet's centre, sits at u_p along the sheet, and the whole sheet turns by the bend about its hinge
// line, whose direction (sin phi_p, cos phi_p, 0) the sheet's in-plane offsets lie along.
std::vector<MtFrame::SheetPf> sheet_of(const LatticeGeometry& g, float spacing_nm, float bend_rad) {
  std::vector<MtFrame::SheetPf> out(static_cast<std::size_t>(g.protofilaments));
  const float R = static_cast<float>(g.radius_nm);
  const float centre = 0.5f * static_cast<float>(g.protofilaments - 1);
  for (int p = 0; p < g.protofilaments; ++p) {
    float rel = static_cast<float>(p) - centre;
    float phi = rel * static_cast<float>(g.twist_rad);
    float c = std::cos(phi), s = std::sin(phi);
    float u = rel * (g.twist_rad < 0 ? -1.0f : 1.0f) * spacing_nm;
    Quat bend = axis_angle(Vec3(s, c, 0.0f), bend_rad);
    MtFrame::SheetPf& o = out[static_cast<std::size_t>(p)];
    o.offset = Vec3(R * (c - 1.0f) + u * s, -R * s + u * c, 0.0f);
    o.bent_axis = bend * Vec3(0.0f, 0.0f, 1.0f);
    o.turn = bend * axis_angle(Vec3(0.0f, 0.0f, 1.0f), -phi);
  }
  return out;
}

MtFrame prepare(const CapModel& model, const CapMicrotubule& mt, double t) {
  MtFrame f;
  f.t = t;
  const MicrotubuleLattice& lat = mt.lattice;
  f.p = cap_frame_params(model.params, t, lat.geometry().spec.dimer_length_nm);
  f.tip_nm = std::clamp(mt.length.length_um(t) * 1000.0, 0.0, lat.length_nm());
  f.blend = static_cast<float>(mt.blend.at(t));
  f.shrinking_end = mt.blend.shrinking_end(t);
  if (f.p.cap_per_growth_nm > 0.0f) {
    // The growth speed over the last second (a finite difference of the continuous L(t), so the cap
    // length changes continuously even where a trace's slope jumps), faded out by the shape blend.
    constexpr double kSpeedWindowS = 1.0;
    double speed_um_per_min = (mt.length.length_um(t) - mt.length.length_um(t - kSpeedWindowS)) / kSpeedWindowS * 60.0;
    f.p.cap_nm += f.p.cap_per_growth_nm * static_cast<float>(std::max(0.0, speed_um_per_min)) * (1.0f - f.blend);
  }
  float flap = f.p.flap_rad == 0.0f ? 0.0f
                                    : value_noise_1d(splitmix64(mt.key ^ 0xF1A9u), f.p.flap_phase,
                                                     NoiseInterp::Smooth);
  f.bend_rad = f.p.bend_rad + f.p.flap_rad * flap;
  f.sheet = sheet_of(lat.geometry(), f.p.sheet_spacing_nm, f.bend_rad);
  auto below = [&](const std::vector<float>& v, double x) {  // first row with v[r] >= x
    return static_cast<std::size_t>(std::lower_bound(v.begin(), v.end(), static_cast<float>(x)) - v.begin());
  };
  f.bulk_rows = below(mt.row_max_s, f.tip_nm - f.p.cap_nm);
  std::size_t end = static_cast<std::size_t>(
      std::upper_bound(mt.row_min_s.begin(), mt.row_min_s.end(), static_cast<float>(f.tip_nm + f.p.cloud_nm)) -
      mt.row_min_s.begin());
  f.end_rows = std::max(end, f.bulk_rows);
  if (mt.fiber.motion().active()) {
    double reach = std::min(mt.fiber.length_nm(), f.tip_nm + f.p.cloud_nm + mt.motion_step_nm);
    auto n = static_cast<std::size_t>(std::ceil(reach / mt.motion_step_nm)) + 2;
    f.motion.resize(n);
    const bool keyed = mt.fiber.motion().shapes != nullptr;
    if (keyed) f.turn.resize(n), f.axis.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      double s = static_cast<double>(k) * mt.motion_step_nm;
      const FiberSample posed = mt.fiber.sample(s, t), rest = mt.fiber.sample(s);
      f.motion[k] = Vec3(posed.position_nm - rest.position_nm);
      if (!keyed) continue;
      // The rotation taking the rest frame (tangent, normal, binormal) to the posed one.
      const glm::mat3 to(posed.tangent, posed.normal, posed.binormal), from(rest.tangent, rest.normal, rest.binormal);
      f.turn[k] = glm::normalize(glm::quat_cast(to * glm::transpose(from)));
      f.axis[k] = Vec3(rest.position_nm);
    }
  }
  return f;
}

inline Vec3 motion_at(const MtFrame& f, const CapMicrotubule& mt, float s) {
  if (f.motion.empty()) return Vec3(0.0f);
  float x = std::max(0.0f, s / static_cast<float>(mt.motion_step_nm));
  auto k = static_cast<std::size_t>(x);
  if (k + 1 >= f.motion.size()) return f.motion.back();
  float u = x - static_cast<float>(k);
  return f.motion[k] + u * (f.motion[k + 1] - f.motion[k]);
}

// A keyed fiber's turn at arc length s (MtFrame::turn): the slot at p turns about the rest axis there.
inline void turn_at(const MtFrame& f, const CapMicrotubule& mt, float s, Quat& q, Vec3& axis) {
  float x = std::max(0.0f, s / static_cast<float>(mt.motion_step_nm));
  auto k = static_cast<std::size_t>(x);
  if (k + 1 >= f.turn.size()) {
    q = f.turn.back(), axis = f.axis.back();
    return;
  }
  float u = x - static_cast<float>(k);
  const Quat& b = glm::dot(f.turn[k], f.turn[k + 1]) < 0.0f ? -f.turn[k + 1] : f.turn[k + 1];
  q = glm::normalize(f.turn[k] * (1.0f - u) + b * u);
  axis = f.axis[k] + u * (f.axis[k + 1] - f.axis[k]);
}

// v1: the slot at rest, moved with the fiber (and turned with a keyed fiber's frame).
inline Transform assembled(const CapMicrotubule& mt, const MtFrame& f, std::size_t m) {
  Transform x = mt.rest(m);
  if (f.motion.empty()) return x;
  const float s = mt.s_of(m);  // s only when it is needed
  if (!f.turn.empty()) {
    Quat q;
    Vec3 a;
    turn_at(f, mt, s, q, a);
    x.position = a + q * (x.position - a);
    x.rotation = q * x.rotation;
  }
  x.position += motion_at(f, mt, s);
  return x;
}

// Its position alone (the same bits), without the rotation a computed rest transform would compose.
inline Vec3 assembled_position(const CapMicrotubule& mt, const MtFrame& f, std::size_t m) {
  Vec3 p = mt.rest_position(m);
  if (f.motion.empty()) return p;
  const float s = mt.s_of(m);
  if (!f.turn.empty()) {
    Quat q;
    Vec3 a;
    turn_at(f, mt, s, q, a);
    p = a + q * (p - a);
  }
  return p + motion_at(f, mt, s);
}

Quat rotation_from_vector(const Vec3& r) {
  float a = glm::length(r);
  if (a < 1e-9f) return Quat(1, 0, 0, 0);
  return axis_angle(r / a, a);
}

// v0: `base` (v1, or near the end the end's shape) displaced and turned by high-frequency 2D value noise
// over (arc length, time), one noise per protofilament and subunit.
inline Transform free_state(const CapMicrotubule& mt, const MtFrame& f, std::size_t m, const Transform& base) {
  const Transform& v1 = base;
  std::uint64_t key = splitmix64(mt.key ^ (static_cast<std::uint64_t>(mt.lattice.pf()[m / 2]) * 2 + (m & 1) + 1) * 0x9E3779B97F4A7C15ull);
  double x = mt.s_of(m) * f.p.free_noise_per_nm, y = f.p.free_noise_phase;
  Vec3 d = f.p.free_disp_nm * vector_noise_2d(key, x, y);
  Vec3 r = f.p.free_rot_rad * vector_noise_2d(splitmix64(key), x, y);
  return {v1.position + d, rotation_from_vector(r) * v1.rotation};
}

// Per-instance uniform number in [0, 1) for the hydrolysis threshold.
inline float instance_uniform(std::uint64_t key, std::size_t m) {
  return static_cast<float>(splitmix64(key ^ (0xA5A5ull + m * 0xD1B54A32D192ED03ull)) >> 40) * 0x1.0p-24f;
}

inline Nucleotide nucleotide_of(const CapMicrotubule& mt, const MtFrame& f, std::size_t m, double d_dimer_nm) {
  if ((m & 1) == 0) return Nucleotide::None;  // alpha: the N-site GTP is never hydrolysed
  if (d_dimer_nm <= 0.0) return f.shrinking_end ? Nucleotide::Gdp : Nucleotide::Gtp;  // free tubulin
  double d = std::max(0.0, f.tip_nm - mt.s_of(m));
  return beta_nucleotide(d, f.shrinking_end, f.p.hydrolysis, instance_uniform(mt.key, m));
}

// The growing IDTF's structured position: the flat, bent sheet, zipping into v1 near the hinge. With
// sigma the monomer's arc length past the hinge, in the slot's frame it sits at the sheet offset plus
// sigma along the bent protofilament (instead of sigma along z), turned by the sheet's turn.
Transform sheet_shape(const CapMicrotubule& mt, const MtFrame& f, std::size_t m, const Transform& v1, float d_dimer) {
  const MtFrame::SheetPf& sp = f.sheet[mt.lattice.pf()[m / 2]];
  float sigma = mt.s_of(m) - static_cast<float>(f.tip_nm - f.p.cap_nm);
  Vec3 local = sp.offset + sigma * (sp.bent_axis - Vec3(0.0f, 0.0f, 1.0f));
  Transform sheet{v1.position + v1.rotation * local, v1.rotation * sp.turn};
  float zip_start = f.p.cap_nm * (1.0f - f.p.zip_fraction);
  float z = smoothstep01((d_dimer - zip_start) / (f.p.cap_nm - zip_start));
  return mix(sheet, v1, z);
}

// The shrinking IDTF's structured position: the dimer on an outward arc of constant curvature from the
// hinge, rigid, so consecutive dimers keep their contact.
Transform curl_shape(const CapMicrotubule& mt, const MtFrame& f, std::size_t m, const Transform& v1, float d_dimer) {
  float kappa = f.p.peel_rad_per_nm;
  float sigma = std::max(0.0f, f.p.cap_nm - d_dimer);  // arc length of the dimer centre from the hinge
  float theta = kappa * sigma;
  if (theta == 0.0f) return v1;
  Vec3 T = v1.rotation * Vec3(0, 0, 1), Nr = v1.rotation * Vec3(1, 0, 0), Y = v1.rotation * Vec3(0, 1, 0);
  // The dimer centre at rest: half a monomer repeat from this monomer along the protofilament.
  float half = 0.5f * static_cast<float>(mt.lattice.geometry().monomer_length_nm);
  Vec3 offset = ((m & 1) == 0 ? half : -half) * T;  // from this monomer to the dimer centre
  Vec3 centre = v1.position + offset;
  Vec3 arc = ((1.0f - std::cos(theta)) / kappa) * Nr + (std::sin(theta) / kappa - sigma) * T;
  Quat turn = axis_angle(Y, theta);
  return {centre + arc + turn * (-offset), turn * v1.rotation};
}

struct MonomerResult {
  Transform x;
  Phase phase;
};

// The full path for a monomer of a row that is not wholly assembled. Returns false beyond the cloud.
bool evaluate_monomer(const CapMicrotubule& mt, const MtFrame& f, std::size_t m, MonomerResult& r,
                      Nucleotide* nucleotide) {
  std::size_t slot = m / 2;
  double s_dimer = mt.lattice.s_nm()[slot];
  double d = f.tip_nm - s_dimer;
  if (d < -static_cast<double>(f.p.cloud_nm)) return false;
  Transform v1 = assembled(mt, f, m);
  if (nucleotide) *nucleotide = nucleotide_of(mt, f, m, d);
  // The instance-dependent timing, in length-time (Fig. 12): t0 = s, t1 = s + cap, evaluated at L(t).
  InstanceTiming idt{s_dimer, s_dimer + f.p.cap_nm};
  float i = idt.raw(f.tip_nm);
  if (i >= 1.0f) {
    r = {v1, Phase::Assembled};
    return true;
  }
  auto dd = static_cast<float>(d);
  float dc = std::max(0.0f, dd);  // free tubulin takes the shape of the end it is next to
  float w = f.blend;
  // The structured place (IDTF shape), blended between growing sheet and shrinking curl.
  Transform shape;
  if (w <= 0.0f) shape = sheet_shape(mt, f, m, v1, dc);
  else if (w >= 1.0f) shape = curl_shape(mt, f, m, v1, dc);
  else shape = mix(sheet_shape(mt, f, m, v1, dc), curl_shape(mt, f, m, v1, dc), w);
  float a = 0.0f;  // how far the cap monomer is attached to its shape (1: no free motion left)
  if (i > 0.0f) {
    float attach = smoothstep01(dd / f.p.join_nm);
    a = attach;
    if (w > 0.0f) {
      float sigma = f.p.cap_nm - dd;
      float broken = smoothstep01((sigma - f.p.break_nm) / f.p.join_nm);
      a = attach + (attach * (1.0f - broken) - attach) * w;
    }
    if (a >= 1.0f) {  // most of a cap: no need for the free state's noise (most of its time)
      r = {shape, Phase::Cap};
      return true;
    }
  }
  // v0 near the end: the free motion about the end's shape, fading to the free motion about the slot
  // across the free cloud, so a dimer joins (or leaves) from close by instead of from its distant slot.
  float g = dd > 0.0f ? 1.0f : smoothstep01(1.0f + dd / std::max(1e-3f, f.p.cloud_nm));
  Transform v0 = free_state(mt, f, m, mix(v1, shape, g));
  if (i <= 0.0f) {
    r = {v0, Phase::Free};
    return true;
  }
  r = {mix(v0, shape, a), Phase::Cap};
  return true;
}

std::size_t count_instances(const CapMicrotubule& mt, const MtFrame& f) {
  const MicrotubuleLattice& lat = mt.lattice;
  std::size_t n = 2 * lat.first_slot(static_cast<int>(f.bulk_rows));
  double limit = f.tip_nm + f.p.cloud_nm;
  for (std::size_t k = lat.first_slot(static_cast<int>(f.bulk_rows)); k < lat.first_slot(static_cast<int>(f.end_rows)); ++k)
    if (lat.s_nm()[k] <= limit) n += 2;
  return n;
}

void write_identity(const CapMicrotubule& mt, std::size_t m, Frame& out, std::size_t o) {
  out.template_id[o] = static_cast<std::uint16_t>(m & 1);
  out.mt[o] = mt.id;
  out.pf[o] = mt.lattice.pf()[m / 2];
  out.row[o] = mt.lattice.row()[m / 2];
  out.subunit[o] = (m & 1) == 0 ? Subunit::Alpha : Subunit::Beta;
}

// The transforms of monomers [m0, m1) of the wholly assembled rows: v1, at rest plus the fiber motion,
// to out from index o on. Precomputed rest transforms are copied; computed ones (rest_on_demand) go
// through a small buffer, so the frame is written with streaming stores either way.
void write_bulk_transforms(const CapMicrotubule& mt, const MtFrame& f, std::size_t m0, std::size_t m1, Frame& out,
                           std::size_t o) {
  const std::size_t n = m1 - m0;
  if (!mt.rest_on_demand() && f.turn.empty()) {  // a turning fiber goes through assembled() below
    stream_copy(&out.qw[o], mt.qw.data() + m0, n * sizeof(float));
    stream_copy(&out.qx[o], mt.qx.data() + m0, n * sizeof(float));
    stream_copy(&out.qy[o], mt.qy.data() + m0, n * sizeof(float));
    stream_copy(&out.qz[o], mt.qz.data() + m0, n * sizeof(float));
    if (f.motion.empty()) {
      stream_copy(&out.px[o], mt.px.data() + m0, n * sizeof(float));
      stream_copy(&out.py[o], mt.py.data() + m0, n * sizeof(float));
      stream_copy(&out.pz[o], mt.pz.data() + m0, n * sizeof(float));
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        std::size_t m = m0 + i;
        Vec3 d = motion_at(f, mt, mt.s_nm[m]);
        out.px[o + i] = mt.px[m] + d.x;
        out.py[o + i] = mt.py[m] + d.y;
        out.pz[o + i] = mt.pz[m] + d.z;
      }
    }
    return;
  }
  constexpr std::size_t kBuffer = 1024;
  alignas(16) float buf[7][kBuffer];
  for (std::size_t b = 0; b < n; b += kBuffer) {
    std::size_t c = std::min(kBuffer, n - b);
    for (std::size_t i = 0; i < c; ++i) {
      Transform x = assembled(mt, f, m0 + b + i);
      buf[0][i] = x.position.x, buf[1][i] = x.position.y, buf[2][i] = x.position.z;
      buf[3][i] = x.rotation.w, buf[4][i] = x.rotation.x, buf[5][i] = x.rotation.y, buf[6][i] = x.rotation.z;
    }
    float* dst[7] = {&out.px[o + b], &out.py[o + b], &out.pz[o + b], &out.qw[o + b],
                     &out.qx[o + b], &out.qy[o + b], &out.qz[o + b]};
    for (int a = 0; a < 7; ++a) stream_copy(dst[a], buf[a], c * sizeof(float));
  }
}

// Every array of monomers [m0, m1) of the wholly assembled rows (m1 <= 2 * first_slot(f.bulk_rows)), to
// out from index o on; velocities with `before` and `after` (frames at t -+ h).
void write_bulk(const CapMicrotubule& mt, const MtFrame& f, std::size_t m0, std::size_t m1, Frame& out, std::size_t o,
                const MtFrame* before, const MtFrame* after, double h) {
  const MicrotubuleLattice& lat = mt.lattice;
  const std::size_t n = m1 - m0;
  // Fast path, with streaming stores (the frame is not read back here).
  write_bulk_transforms(mt, f, m0, m1, out, o);
  // Protofilament and row per monomer from the lattice's per-slot arrays, through a small buffer so
  // the frame is still written with streaming stores.
  {
    constexpr std::size_t kBuffer = 2048;
    alignas(16) std::int32_t pf_buf[kBuffer], row_buf[kBuffer];
    const auto& lat_pf = lat.pf();
    const auto& lat_row = lat.row();
    for (std::size_t b = 0; b < n; b += kBuffer) {
      std::size_t c = std::min(kBuffer, n - b);
      for (std::size_t i = 0; i < c; ++i) {
        std::size_t slot = (m0 + b + i) / 2;
        pf_buf[i] = lat_pf[slot];
        row_buf[i] = lat_row[slot];
      }
      stream_copy(&out.pf[o + b], pf_buf, c * sizeof(std::int32_t));
      stream_copy(&out.row[o + b], row_buf, c * sizeof(std::int32_t));
    }
  }
  static_assert(sizeof(Phase) == 1);
  stream_fill(reinterpret_cast<std::uint8_t*>(&out.phase[o]), static_cast<std::uint8_t>(Phase::Assembled), n);
  stream_fill(&out.mt[o], mt.id, n);
  // Nucleotides: GDP far behind the tip, per beta near it.
  double gdp_before = f.tip_nm - f.p.hydrolysis.all_gdp_beyond_nm();
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t m = m0 + i;
    bool beta = (m & 1) != 0;
    out.template_id[o + i] = beta ? 1 : 0;
    out.subunit[o + i] = beta ? Subunit::Beta : Subunit::Alpha;
    if (!beta) {
      out.nucleotide[o + i] = Nucleotide::None;
      continue;
    }
    double s_dimer = lat.s_nm()[m / 2];
    // The beta's own arc length only near the tip (on the computed-rest path it costs a lattice lookup).
    out.nucleotide[o + i] = f.shrinking_end || s_dimer < gdp_before - lat.geometry().monomer_length_nm
                                ? Nucleotide::Gdp
                                : (mt.s_of(m) < gdp_before ? Nucleotide::Gdp : nucleotide_of(mt, f, m, f.tip_nm - s_dimer));
  }
  if (before && after) {
    auto inv = static_cast<float>(0.5 / h);
    std::size_t fast = 2 * lat.first_slot(static_cast<int>(std::min({f.bulk_rows, before->bulk_rows, after->bulk_rows})));
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t m = m0 + i;
      Vec3 v;
      if (m < fast && !f.turn.empty()) {
        v = (assembled_position(mt, *after, m) - assembled_position(mt, *before, m)) * inv;
      } else if (m < fast) {
        float s = mt.s_of(m);
        v = (motion_at(*after, mt, s) - motion_at(*before, mt, s)) * inv;
      } else {
        MonomerResult a{}, b{};
        evaluate_monomer(mt, *before, m, a, nullptr);
        evaluate_monomer(mt, *after, m, b, nullptr);
        v = (b.x.position - a.x.position) * inv;
      }
      out.vx[o + i] = v.x;
      out.vy[o + i] = v.y;
      out.vz[o + i] = v.z;
    }
  }
}

// The wholly assembled rows of one microtubule at one time, described rather than written
// (EvaluateOptions::defer_assembled): write() gives what fill_microtubule would have written.
class DeferredBulk final : public DeferredInstances {
 public:
  DeferredBulk(const CapMicrotubule& mt, MtFrame f, const MtFrame* before, const MtFrame* after, double h)
      : mt_(mt), f_(std::move(f)), velocities_(before && after), h_(h) {
    if (velocities_) before_ = *before, after_ = *after;
    bulk_ = 2 * mt_.lattice.first_slot(static_cast<int>(f_.bulk_rows));
    std::uint64_t k = splitmix64(mt_.serial ^ 0xB0C4ull);
    for (const Vec3& d : f_.motion)
      for (int a = 0; a < 3; ++a) k = splitmix64(k ^ float_bits(d[a]));
    for (const Quat& q : f_.turn)
      for (int a = 0; a < 4; ++a) k = splitmix64(k ^ float_bits(q[a]));
    key_ = k;
  }
  void write(std::size_t first, std::size_t n, Frame& out, std::size_t at) const override {
    TUBULE_CHECK_LE(first + n, bulk_);
    TUBULE_CHECK(out.vx.empty() || velocities_);  // velocities only where the frame has them
    bool v = velocities_ && !out.vx.empty();
    write_bulk(mt_, f_, first, first + n, out, at, v ? &before_ : nullptr, v ? &after_ : nullptr, h_);
  }
  void positions(std::size_t first, std::size_t n, Vec3* out) const override {
    for (std::size_t i = 0; i < n; ++i) out[i] = assembled_position(mt_, f_, first + i);
  }
  std::int32_t microtubule() const override { return mt_.id; }
  int protofilaments() const override { return mt_.lattice.geometry().protofilaments; }
  int rows() const override { return static_cast<int>(f_.bulk_rows); }
  std::size_t row_begin(int r) const override { return 2 * mt_.lattice.first_slot(r); }
  std::uint64_t content_key(std::size_t first, std::size_t n) const override {
    return splitmix64(key_ ^ (first * 0x9E3779B97F4A7C15ull) ^ (n << 1));
  }
  std::size_t size() const { return bulk_; }

 private:
  static std::uint64_t float_bits(float x) {
    std::uint32_t u;
    std::memcpy(&u, &x, 4);
    return u;
  }
  const CapMicrotubule& mt_;
  MtFrame f_, before_, after_;
  bool velocities_;
  double h_;
  std::size_t bulk_ = 0;
  std::uint64_t key_ = 0;
};

void fill_microtubule(const CapMicrotubule& mt, const MtFrame& f, Frame& out, std::size_t o,
                      const MtFrame* before, const MtFrame* after, double h, bool defer) {
  const MicrotubuleLattice& lat = mt.lattice;
  std::size_t bulk = 2 * lat.first_slot(static_cast<int>(f.bulk_rows));
  if (!defer) write_bulk(mt, f, 0, bulk, out, o, before, after, h);
  bool vel = before && after;
  // The cap and the free cloud.
  std::size_t w = o + bulk;
  std::size_t end = 2 * lat.first_slot(static_cast<int>(f.end_rows));
  for (std::size_t m = bulk; m < end; ++m) {
    MonomerResult r{};
    Nucleotide nuc = Nucleotide::None;
    if (!evaluate_monomer(mt, f, m, r, &nuc)) continue;
    out.set_transform(w, r.x);
    out.phase[w] = r.phase;
    out.nucleotide[w] = nuc;
    write_identity(mt, m, out, w);
    if (vel) {
      MonomerResult a{}, b{};
      // Outside the cloud at t -+ h: the monomer has no position there; hold it.
      if (!evaluate_monomer(mt, *before, m, a, nullptr)) a = r;
      if (!evaluate_monomer(mt, *after, m, b, nullptr)) b = r;
      Vec3 v = (b.x.position - a.x.position) * static_cast<float>(0.5 / h);
      out.vx[w] = v.x;
      out.vy[w] = v.y;
      out.vz[w] = v.z;
    }
    ++w;
  }
}

}  // namespace

void evaluate_cap(const CapModel& model, double t, Frame& out, double velocity_h_s, bool defer_assembled) {
  const auto& mts = model.microtubules;
  std::size_t n = mts.size();
  bool vel = velocity_h_s > 0.0;
  std::vector<MtFrame> frames(n), before(vel ? n : 0), after(vel ? n : 0);
  std::vector<std::size_t> offset(n + 1, 0);
  parallel_for(n, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      frames[k] = prepare(model, mts[k], t);
      if (vel) {
        before[k] = prepare(model, mts[k], t - velocity_h_s);
        after[k] = prepare(model, mts[k], t + velocity_h_s);
      }
      offset[k + 1] = count_instances(mts[k], frames[k]);
    }
  });
  std::size_t base = out.size();
  offset[0] = base;
  for (std::size_t k = 0; k < n; ++k) offset[k + 1] += offset[k];
  if (vel) TUBULE_CHECK_EQ(out.vx.size(), base);
  // Every array of every appended instance is written below (velocities only with `vel`; a frame that
  // already carries velocity arrays gets zeros for these instances).
  bool zero_velocity = !vel && !out.vx.empty();
  out.resize_for_overwrite(offset[n], vel || zero_velocity);
  if (zero_velocity)
    for (auto* v : {&out.vx, &out.vy, &out.vz}) std::fill(v->begin() + static_cast<std::ptrdiff_t>(base), v->end(), 0.0f);
  // Deferred bulk rows: described, left unwritten (a frame with zeroed velocities writes them: rare).
  const bool defer = defer_assembled && !zero_velocity;
  if (defer) {
    for (std::size_t k = 0; k < n; ++k) {
      auto run = std::make_shared<DeferredBulk>(mts[k], frames[k], vel ? &before[k] : nullptr, vel ? &after[k] : nullptr,
                                                velocity_h_s);
      if (run->size() == 0) continue;
      DeferredRun d;
      d.begin = offset[k];
      d.count = run->size();
      d.written.assign((d.count + 63) / 64, 0);
      d.source = std::move(run);
      out.deferred.push_back(std::move(d));
    }
  }
  parallel_for(n, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k)
      fill_microtubule(mts[k], frames[k], out, offset[k], vel ? &before[k] : nullptr, vel ? &after[k] : nullptr,
                       velocity_h_s, defer);
  });
}

CapMonomer evaluate_cap_monomer(const CapModel& model, const CapMicrotubule& mt, std::size_t monomer, double t) {
  MtFrame f = prepare(model, mt, t);
  CapMonomer c;
  MonomerResult r{};
  Nucleotide nuc = Nucleotide::None;
  c.instanced = evaluate_monomer(mt, f, monomer, r, &nuc);
  c.x = r.x;
  c.phase = r.phase;
  c.nucleotide = nuc;
  return c;
}

}  // namespace tubule
