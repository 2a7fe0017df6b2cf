// The cap generator (paper section 5.3, Figs. 9-12): the microtubule instance of the section-3
// framework. Every alpha and beta monomer m of a microtubule's lattice moves between two time-varying
// keyframes,
//   v1 (AssembledState): its lattice slot along the fiber, moving with the fiber's low-frequency noise;
//   v0 (FreeState):      v1 displaced and turned by high-frequency 2D value noise over (arc length,
//                        time), so free tubulin reads as dissolved and Brownian yet stays near its slot;
// with instance-dependent timing from the length track: remapping time to length (Fig. 12), monomer m
// at arc length s_m has InstanceTiming {t0 = s_m, t1 = s_m + cap_length} evaluated at L(t), i.e.
// i_m = clamp((L(t) - s_m) / cap_length, 0, 1): assembled (i = 1) more than the cap length behind the
// tip, in the cap (0 < i < 1) within it, free (i = 0) beyond the tip. Since i follows each slot's own
// axial position, tubulin joins and leaves only at its protofilament's end. The phase is decided per
// dimer (its centre), so a dimer joins and leaves as one.
//
// The transition functions (IDTF) are built from both keyframes, x = f(v0, v1, m, i) (the cap's
// shapes are made from the slot geometry of v1, and the free motion of v0 fades in near the tip):
//  - growing (Fig. 9b): the protofilaments of the cap are unrolled into a flat sheet, side by side at
//    sheet_pf_spacing_nm, opening at the seam; the sheet is turned away from the axis by
//    sheet_bend_deg about a hinge line where the cap meets the tube, flapping with low-frequency noise,
//    and zips into the tube over the last zip_fraction of the cap towards the hinge.
//  - shrinking (Fig. 9d): each protofilament of the cap curls outward in the plane of the axis and its
//    own radial direction, peel_curvature_deg_per_dimer per dimer (GDP protofilaments: ~20-23 deg per
//    dimer, Müller-Reichert 1998, Wang & Nogales 2005), consecutive dimers staying in contact (an arc
//    of constant curvature); dimers curled beyond peel_break_dimers break off and become free tubulin.
//  - both: within join_length_nm of the tip the free motion fades out (growth) or in (shrinkage).
//    Free tubulin next to the end moves about the end's shape rather than its slot (fading back to its
//    slot across the free cloud), so a dimer joins and leaves from close by: no jumps at the tip.
//  - at catastrophe and rescue the two IDTFs are blended by ShapeBlend over transition_s (Fig. 11).
// Hydrolysis (hydrolysis.h): betas behind a growing tip are GTP, then GDP over hydrolysis_region_nm
// centred gtp_cap_length_nm behind it (the cap's mean length); a shrinking end is all GDP. Free tubulin carries GTP ahead of a growing
// end and GDP when just released by a shrinking one. Alpha reports Nucleotide::None.
//
// Speed: per frame and microtubule L(t), the blend and the Params are evaluated once; the rows wholly
// more than the cap length behind the tip are copied from precomputed rest transforms (plus the fiber
// motion, interpolated from a coarse table), or, for the render path, left as a deferred run of the
// frame that writes them only where they are needed (anim/frame.h); only the cap and the free cloud
// take the IDTF path. Only free tubulin within free_cloud_length_nm ahead of the tip is instanced.
//
// Not modelled: curved (rather than flat) growing sheets and flared growing ends (McIntosh 2018),
// oligomers and rings released by shrinking ends (Mandelkow 1991), lattice compaction moving with the
// tip, and rotation of assembled monomers by the fiber's noise motion (only their positions follow it; a
// fiber with keyed shapes, such as a Cytosim fiber, turns its monomers with its frames as well).
#pragma once

#include "anim/frame.h"
#include "anim/timing.h"
#include "anim/track.h"
#include "dynamics/hydrolysis.h"
#include "dynamics/length_track.h"
#include "fiber/fiber.h"
#include "lattice/lattice.h"
#include "lattice/lattice_place.h"

#include <cstdint>
#include <vector>

namespace tubule {

struct CapParams {
  // Extent.
  Param cap_length_nm = 60.0;         // the interpolating region behind the tip (sheet or curls); > 0
  Param free_cloud_length_nm = 60.0;  // free tubulin instanced this far ahead of the tip
  Param join_length_nm = 16.2;        // free motion fades within this distance of the tip (two dimers)
  // v0: free tubulin.
  Param free_displacement_nm = 8.0;   // amplitude of the displacement noise
  Param free_rotation_deg = 60.0;     // amplitude of the rotation noise (a rotation vector per channel)
  Param free_noise_per_nm = 0.25;     // noise cells per nm of arc length (high: neighbours independent)
  Param free_noise_hz = 1.5;          // noise cells per second (keyframed: the noise phase is its integral)
  // Growing sheet.
  Param sheet_bend_deg = 15.0;        // turn of the sheet away from the axis about the hinge
  Param sheet_flap_deg = 4.0;         // amplitude of the low-frequency flapping of the bend
  Param sheet_flap_hz = 0.4;          // flapping noise cells per second (keyframed: phase = its integral)
  // Sheet length following growth speed (Chrétien, Fuller & Karsenti 1995: longer sheets at faster
  // growth): while growing, the cap is this many nm longer per um/min of growth speed (0 = fixed).
  Param cap_length_per_growth_nm = 0.0;
  Param sheet_pf_spacing_nm = 4.9;    // protofilament spacing in the sheet (Baker & Amos 1978: ~4.9 nm)
  Param zip_fraction = 0.6;           // part of the cap next to the hinge where the sheet zips up, (0, 1]
  // Shrinking ram's horns.
  Param peel_curvature_deg_per_dimer = 20.0;  // Müller-Reichert 1998: GDP ~20-23 deg per dimer
  Param peel_break_dimers = 4.0;              // curled dimers beyond this many break off
  Param transition_s = 1.0;                   // growing <-> shrinking IDTF blend time (Fig. 11)
  // Hydrolysis (dynamics/hydrolysis.h).
  Param gtp_cap_length_nm = 460.0;    // Seetapun, Castle & Odde 2012: ~0.46 um in cells
  Param hydrolysis_region_nm = 200.0; // a visual choice (see hydrolysis.h)
  bool operator==(const CapParams&) const = default;
};

// The parameters at one time (Params evaluated), in nm and radians.
struct CapFrameParams {
  float cap_nm, cloud_nm, join_nm;
  float free_disp_nm, free_rot_rad;
  float bend_rad, flap_rad, sheet_spacing_nm, zip_fraction;
  float peel_rad_per_nm, break_nm;
  float free_noise_per_nm;
  double free_noise_phase, flap_phase;  // noise cells passed since t = 0 (integrals of the frequencies)
  float cap_per_growth_nm;              // nm of cap per um/min of growth
  HydrolysisProfile hydrolysis;
};
CapFrameParams cap_frame_params(const CapParams& p, double t, double dimer_length_nm);

// One dynamic microtubule: its fiber, lattice and length track, and the precomputed rest data.
struct CapMicrotubule {
  std::int32_t id = 0;
  Fiber fiber;
  MicrotubuleLattice lattice;
  LengthTrack length;
  ShapeBlend blend;
  std::uint64_t key = 0;  // random-stream key of this microtubule's cap noise (Purpose::Cap)
  std::uint64_t serial = 0;  // unique to each build: what deferred frames' cache keys start from

  // Per monomer (index 2 slot + 0 alpha / 1 beta): world rest transform (v1 at rest) and arc length,
  // precomputed (RestTransforms::Keep), or, on a straight fiber without lattice noise, computed when
  // needed (the same values; no per-monomer arrays). Protofilament and row come from the lattice.
  std::vector<float> px, py, pz, qw, qx, qy, qz, s_nm;
  FiberFrames frames;  // of `fiber`
  bool rest_on_demand() const { return px.empty(); }
  Transform rest(std::size_t m) const;
  Vec3 rest_position(std::size_t m) const;  // rest(m).position, cheaper when computed
  float s_of(std::size_t m) const;
  // Per row: smallest and largest dimer arc length.
  std::vector<float> row_min_s, row_max_s;
  double motion_step_nm = 100.0;  // spacing of the per-frame fiber-motion table
};

inline Transform CapMicrotubule::rest(std::size_t m) const {
  if (!rest_on_demand()) return {Vec3(px[m], py[m], pz[m]), Quat(qw[m], qx[m], qy[m], qz[m])};
  return place_monomer(lattice, fiber, frames, LatticeNoise{}, m / 2, (m & 1) == 0 ? Subunit::Alpha : Subunit::Beta);
}

inline Vec3 CapMicrotubule::rest_position(std::size_t m) const {
  if (!rest_on_demand()) return {px[m], py[m], pz[m]};
  return place_monomer_position(lattice, fiber, frames, m / 2, (m & 1) == 0 ? Subunit::Alpha : Subunit::Beta);
}

inline float CapMicrotubule::s_of(std::size_t m) const {
  if (!rest_on_demand()) return s_nm[m];
  return static_cast<float>(lattice.monomer_s(m / 2, (m & 1) == 0 ? Subunit::Alpha : Subunit::Beta));
}

// Whether a microtubule keeps its monomers' rest transforms (32 B per monomer; a frame copies them) or,
// where that is cheap (a straight fiber without lattice noise), computes them each frame: no memory and
// a faster build, but 2.5-3 times the time of a frame written in full; a deferred frame pays instead in
// the renderer's pass over positions (cell-300: 0.5 s against 0.28 s; docs/performance.md).
// build_microtubules computes them only for scenes too big to keep them (kKeepRestTransformsUpTo).
enum class RestTransforms { Keep, ComputeWhereCheap };
inline constexpr std::size_t kKeepRestTransformsUpTo = std::size_t{16} << 20;  // monomers, ~512 MB

// Builds a microtubule; `lattice` lies along `fiber` (lattice.length_nm() <= fiber.length_nm()).
CapMicrotubule build_cap_microtubule(std::int32_t id, Fiber fiber, MicrotubuleLattice lattice, const LatticeNoise& noise,
                                     LengthTrack length, const CapParams& params, std::uint64_t seed,
                                     RestTransforms rest = RestTransforms::Keep);

struct CapModel {
  CapParams params;
  std::vector<CapMicrotubule> microtubules;
};

// Appends every instanced monomer of every microtubule at time t to `out` (from out.size() on). With
// velocity_h_s > 0, fills out.v* for the appended instances by a central difference over +-h (out must
// then already carry velocity arrays of its current size). With defer_assembled, the wholly assembled
// rows of each microtubule become a deferred run of `out` (anim/frame.h) that refers to `model`: written
// only when materialized, with the same values. Pure and deterministic; parallel.
void evaluate_cap(const CapModel& model, double t, Frame& out, double velocity_h_s = 0.0, bool defer_assembled = false);

// One monomer at time t, and its phase (tests and tools; evaluate_cap gives the same values).
struct CapMonomer {
  Transform x;
  Phase phase = Phase::Free;
  Nucleotide nucleotide = Nucleotide::None;
  bool instanced = false;  // false beyond the free cloud
};
CapMonomer evaluate_cap_monomer(const CapModel& model, const CapMicrotubule& mt, std::size_t monomer, double t);

}  // namespace tubule
