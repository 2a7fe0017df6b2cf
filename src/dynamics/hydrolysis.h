// GTP hydrolysis along the lattice (DESIGN.md "Dynamics"; paper section 6, Fig. 13b): every
// beta-tubulin within gtp_cap_length_nm of a growing tip holds GTP; beyond a transition region of
// hydrolysis_region_nm all hold GDP; inside the region the fraction of GDP rises linearly with the
// distance, each beta flipping at its own threshold (a per-instance uniform number), so a beta that has
// hydrolysed stays GDP as the tip moves on. A shrinking end has lost its cap: every lattice beta is GDP.
// Alpha-tubulin's GTP (the N-site) is never hydrolysed and is not reported (Nucleotide::None).
//
// Defaults: the GTP cap of growing ends in cells is ~750 subunits, ~58 layers, ~0.46 um (Seetapun,
// Castle & Odde 2012 Curr Biol 22:1681); in vitro it ranges from one layer to 100-200 subunits (as cited
// there). The region's width is a visual choice: hydrolysis is first order, ~0.1-0.3 /s (check; Bieling
// 2007, Maurer 2012), which at 7 um/min growth spreads over a few hundred nm.
#pragma once

#include "anim/frame.h"

namespace tubule {

struct HydrolysisProfile {
  double gtp_cap_length_nm = 460.0;
  double hydrolysis_region_nm = 200.0;
};

// State of a lattice beta-tubulin `distance_nm` (>= 0) behind the tip. `threshold` in [0, 1) is the
// instance's own uniform number; `shrinking_end` when the end has lost its cap.
inline Nucleotide beta_nucleotide(double distance_nm, bool shrinking_end, const HydrolysisProfile& h,
                                  float threshold) {
  if (shrinking_end) return Nucleotide::Gdp;
  if (distance_nm <= h.gtp_cap_length_nm) return Nucleotide::Gtp;
  double beyond = distance_nm - h.gtp_cap_length_nm;
  if (beyond >= h.hydrolysis_region_nm) return Nucleotide::Gdp;
  double gdp_fraction = beyond / h.hydrolysis_region_nm;
  return static_cast<double>(threshold) < gdp_fraction ? Nucleotide::Gdp : Nucleotide::Gtp;
}

}  // namespace tubule
