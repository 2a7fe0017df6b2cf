// The schema of [dna] (dna/dna.h: procedural B-DNA and its wound-to-unwound transition, Fig. 14),
// included by describe.h.
#pragma once

#include "dna/dna.h"

#include <span>

namespace tubule {

inline constexpr EnumName<UnwindDirection> kUnwindDirectionNames[] = {
    {UnwindDirection::FromStart, "from_start"}, {UnwindDirection::FromEnd, "from_end"}};

// A DNA path's control points: within 10 mm (a DNA of the largest base_pairs is 3.4 mm long); the
// path's length is also counted against memory (validate.cpp), as its fiber table holds a node per 20 nm.
inline constexpr double kMaxDnaPlaceNm = 1e7;

template <class V>
void describe(V& v, DnaPoint& p) {
  v.field({"x_nm", "nm", "control point of the DNA's path", -kMaxDnaPlaceNm, kMaxDnaPlaceNm}, p.x_nm);
  v.field({"y_nm", "nm", "", -kMaxDnaPlaceNm, kMaxDnaPlaceNm}, p.y_nm);
  v.field({"z_nm", "nm", "", -kMaxDnaPlaceNm, kMaxDnaPlaceNm}, p.z_nm);
}

template <class V>
void describe(V& v, DnaUnwindParams& p) {
  v.field({"start_s", "s", "time the first base-pair step starts unwinding", 0, kMaxTimeS}, p.start_s);
  v.field({"end_s", "s", "time the last step is unwound", 0, kMaxTimeS}, p.end_s);
  v.field({"travel_s", "s", "each step's own unwinding time: the width of the unwinding front", 0, kMaxTimeS},
          p.travel_s);
  v.choice({"direction", "", "where the unwinding starts (that end stays in place; the wound part turns)"},
           p.direction, std::span(kUnwindDirectionNames));
  v.choice({"easing", "", "easing curve of each step's interpolation parameter"}, p.easing, std::span(kEasingNames));
  v.field({"opening_nm", "nm", "extra rise of an A-T step halfway through unwinding (G-C steps: 2/3 of it)", 0, 100},
          p.opening_nm);
}

template <class V>
void describe(V& v, DnaParams& p) {
  v.field({"base_pairs", "", "number of base pairs", 2, 10000000}, p.base_pairs);
  v.field({"sequence", "", "strand I from base pair 0, letters A C G T, repeated to base_pairs; \"\" = random "
                           "(from scene.seed)"},
          p.sequence);
  v.field({"rise_nm", "nm", "rise per base pair (B-DNA fibre: 0.338)", 0.01, 10}, p.rise_nm);
  v.field({"bp_per_turn", "", "base pairs per helical turn (fibre model 10, in solution 10.5)", 2.5, 1000},
          p.bp_per_turn);
  v.field({"ladder_rise_nm", "nm", "base-pair spacing of the unwound ladder; 0 = the helix's phosphate-phosphate "
                                   "distance, so the backbone keeps its length",
           0, 100},
          p.ladder_rise_nm);
  v.field({"phase_deg", "deg", "rotation of base pair 0 about the axis", -360, 360}, p.phase_deg);
  v.field({"twist_noise_deg", "deg", "thermal twist fluctuation of each wound step (a time-varying keyframe)", 0, 90},
          p.twist_noise_deg);
  v.field({"twist_noise_hz", "1/s", "frequency of the twist noise", 0, 1000}, p.twist_noise_hz);
  v.table_array({"point", "", "the path, as control points of a cubic spline (at least 2); none = straight along "
                              "+z, centred at the origin"},
                p.point);
  v.table({"unwind", "", "the wound-to-unwound transition"}, p.unwind);
}

}  // namespace tubule
