// GTP hydrolysis along the lattice (DESIGN.md "Dynamics"; paper section 6, Fig. 13b): behind a
// growing tip, beta-tubulin holds GTP, then the fraction of GDP rises linearly over a transition region
// of hydrolysis_region_nm centred on gtp_cap_length_nm, each beta flipping at its own threshold (a
// per-instance uniform number), so a beta that has hydrolysed stays GDP as the tip moves on. Centring
// the region makes gtp_cap_length_nm the cap's mean length: 13 protofilaments x 460 nm / 8.1 nm per dimer
// = ~740 GTP-tubulins at the defaults, the ~750 of Seetapun 2012 (a region that started at the cap's
// end would add half its width: ~890). A cap shorter than half the region narrows the region to keep
// that mean. A shrinking end has lost its cap: every lattice beta is GDP. Alpha-tubulin's GTP (the
// N-site) is never hydrolysed and is not reported (Nucleotide::None).
//
// Defaults: the GTP cap of growing ends in cells is ~750 subunits, ~58 layers, ~0.46 um (Seetapun,
// Castle & Odde 2012 Curr Biol 22:1681); in vitro it ranges from one layer to 100-200 subunits (as cited
// there). The region's width is a visual choice: hydrolysis is first order, ~0.1-0.3 /s (check; Bieling
// 2007, Maurer 2012), which at 7 um/min growth spreads over a few hundred nm.
#pragma once

#include "anim/frame.h"

#include <algorithm>

namespace tubule {

struct HydrolysisProfile {
  double gtp_cap_length_nm = 460.0;
  double hydrolysis_region_nm = 200.0;
  // Half the transition region's width, narrowed so that it never reaches past the tip.
  double half_region_nm() const { return std::min(0.5 * hydrolysis_region_nm, gtp_cap_length_nm); }
  double all_gtp_within_nm() const { return gtp_cap_length_nm - half_region_nm(); }
  double all_gdp_beyond_nm() const { return gtp_cap_length_nm + half_region_nm(); }
};

// State of a lattice beta-tubulin `distance_nm` (>= 0) behind the tip. `threshold` in [0, 1) is the
// instance's own uniform number; `shrinking_end` when the end has lost its cap.
inline Nucleotide beta_nucleotide(double distance_nm, bool shrinking_end, const HydrolysisProfile& h,
                                  float threshold) {
  if (shrinking_end) return Nucleotide::Gdp;
  const double start = h.all_gtp_within_nm(), end = h.all_gdp_beyond_nm();
  if (distance_nm <= start) return Nucleotide::Gtp;
  if (distance_nm >= end) return Nucleotide::Gdp;
  double gdp_fraction = (distance_nm - start) / (end - start);
  return static_cast<double>(threshold) < gdp_fraction ? Nucleotide::Gdp : Nucleotide::Gtp;
}

}  // namespace tubule
