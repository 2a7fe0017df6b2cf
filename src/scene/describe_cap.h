// The schema of [microtubules] and [microtubules.cap] (cap/microtubules.h, cap/cap.h: the cap generator
// of the paper's section 5.3), included by describe.h. Every cap key that is a Param may be keyframed.
// The groups are the viewer's panels: fiber, lattice, dynamics, cap, hydrolysis.
#pragma once

#include "cap/microtubules.h"
#include "scene/describe_dynamics.h"
#include "scene/describe_lattice.h"

#include <span>

namespace tubule {

inline constexpr EnumName<MicrotubuleLayout> kMicrotubuleLayoutNames[] = {{MicrotubuleLayout::Line, "line"},
                                                                          {MicrotubuleLayout::Aster, "aster"},
                                                                          {MicrotubuleLayout::Network, "network"}};

template <class V>
void describe(V& v, DynamicsOverride& p) {
  v.field({"index", "", "the microtubule this replaces [microtubules.dynamics] for (0-based)", 0, 99999}, p.index);
  describe(v, p.dynamics);
}

template <class V>
void describe(V& v, CapParams& p) {
  v.field({"cap_length_nm", "nm", "the cap: the region behind the tip between free and assembled (sheet or curls)",
           0.1, 1e5},
          p.cap_length_nm);
  v.field({"free_cloud_length_nm", "nm", "free tubulin is instanced this far ahead of the tip", 0, 1e6},
          p.free_cloud_length_nm);
  v.field({"join_length_nm", "nm", "within this distance of the tip the free motion fades out / in", 0.01, 1e4},
          p.join_length_nm);
  group(v, "cap", "free tubulin");
  v.field({"free_displacement_nm", "nm", "free tubulin: amplitude of the high-frequency displacement noise", 0, 1e4},
          p.free_displacement_nm);
  v.field({"free_rotation_deg", "deg", "free tubulin: amplitude of the rotation noise", 0, 360}, p.free_rotation_deg);
  v.field({"free_noise_per_nm", "1/nm", "free tubulin: noise cells per nm along the microtubule", 0, 100},
          p.free_noise_per_nm);
  v.field({"free_noise_hz", "1/s", "free tubulin: noise cells per second (keyframed: the phase is its integral)", 0, 1000}, p.free_noise_hz);
  group(v, "cap", "growing: the sheet");
  v.field({"sheet_bend_deg", "deg", "growing: the sheet's turn away from the axis about the hinge", -90, 90},
          p.sheet_bend_deg);
  v.field({"sheet_flap_deg", "deg", "growing: amplitude of the sheet's low-frequency flapping", 0, 90},
          p.sheet_flap_deg);
  v.field({"sheet_flap_hz", "1/s", "growing: flapping noise cells per second (keyframed: the phase is its integral)", 0, 100}, p.sheet_flap_hz);
  v.field({"sheet_pf_spacing_nm", "nm", "growing: protofilament spacing in the sheet (Baker & Amos 1978: ~4.9)", 0.1,
           20},
          p.sheet_pf_spacing_nm);
  v.field({"cap_length_per_growth_nm", "nm/(um/min)", "growing: the cap is this much longer per um/min of growth "
                                                     "speed (Chrétien 1995: longer sheets at faster growth); 0 = fixed",
           0, 1e4},
          p.cap_length_per_growth_nm);
  v.field({"zip_fraction", "", "growing: part of the cap next to the hinge where the sheet zips into the tube",
           0.001, 1},
          p.zip_fraction);
  group(v, "cap", "shrinking: ram's horns");
  v.field({"peel_curvature_deg_per_dimer", "deg", "shrinking: curl per dimer (GDP: ~20-23, Müller-Reichert 1998)",
           0, 90},
          p.peel_curvature_deg_per_dimer);
  v.field({"peel_break_dimers", "", "shrinking: curled dimers beyond this many break off as free tubulin", 0, 1000},
          p.peel_break_dimers);
  group(v, "cap", "growing <-> shrinking");
  v.field({"transition_s", "s", "growing <-> shrinking shapes are blended over this time (paper Fig. 11; keyframed: the value when a blend starts)", 0, 1e4},
          p.transition_s);
  group(v, "hydrolysis");
  v.field({"gtp_cap_length_nm", "nm", "the GTP cap's mean length behind a growing tip: half the betas here hold GDP (Seetapun 2012: ~460 nm, ~750 GTP-tubulins in cells)", 0,
           1e6},
          p.gtp_cap_length_nm);
  v.field({"hydrolysis_region_nm", "nm", "the GDP fraction rises from 0 to 1 over this distance, centred on gtp_cap_length_nm", 0, 1e6},
          p.hydrolysis_region_nm);
}

template <class V>
void describe(V& v, MicrotubulesParams& p) {
  group(v, "fiber");
  v.field({"count", "", "number of microtubules (layout = \"network\": on the first `count` fibers of [fibers])", 1,
           100000},
          p.count);
  v.choice({"layout", "", "straight fibers along +z side by side, an aster from a centrosome at the origin, or along "
                          "the random-walk fibers of [fibers] in its [cell]"},
           p.layout, std::span(kMicrotubuleLayoutNames));
  v.field({"fiber_length_um", "um", "line and aster: every fiber's length, the longest a microtubule can grow "
                                    "(network: each fiber's own length)",
           0.01, 1000},
          p.fiber_length_um);
  v.field({"centrosome_radius_um", "um", "aster: fibers start this far from the centre", 0, 100},
          p.centrosome_radius_um);
  group(v, "fiber", "motion");
  v.field({"motion_amplitude_nm", "nm", "line and aster: fiber motion, peak displacement (0 = at rest; network: "
                                        "[fibers.motion])",
           0, 1e5},
          p.motion_amplitude_nm);
  v.field({"motion_frequency_per_um", "1/um", "fiber motion: noise cells per um of arc length", 0, 100},
          p.motion_frequency_per_um);
  v.field({"motion_frequency_per_s", "1/s", "fiber motion: noise cells per second (keyframed: the noise phase is its integral)", 0, 100}, p.motion_frequency_per_s);
  group(v, "lattice");
  v.table({"lattice", "", "the lattice of every microtubule (Chrétien–Wade)"}, p.lattice);
  group(v, "dynamics");
  v.table({"dynamics", "", "length over time: stochastic dynamic instability, a measured trace or keyframes"},
          p.dynamics);
  group(v, "cap");
  v.table({"cap", "", "the cap generator: free tubulin, growing sheet, shrinking curls, hydrolysis"}, p.cap);
  group(v, "dynamics");  // per microtubule
  v.table_array({"override", "", "one microtubule's own length over time (its `index` and the keys of "
                                 "[microtubules.dynamics], defaults where not given), e.g. its measured trace"},
                p.overrides);
}

}  // namespace tubule
