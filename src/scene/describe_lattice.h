// The schema of a lattice table (lattice/lattice_spec.h: Chrétien–Wade architecture, bending noise,
// compaction), included by describe.h. Cross-key problems (lattice_spec_problems) are reported by
// validate.cpp.
#pragma once

#include "lattice/lattice_spec.h"

namespace tubule {

template <class V>
void describe(V& v, LatticeSpec& p) {
  v.field({"protofilaments", "", "N, protofilaments (Chrétien et al. 1991: 12-17 in vitro, 13 in cells)", 11, 16},
          p.protofilaments);
  v.field({"start", "", "S, helix start in monomers; 3 = the common 13_3", 2, 4}, p.start);
  v.field({"dimer_length_nm", "nm", "dimer repeat along a protofilament (8.1-8.2 nm, Baker & Amos 1978)", 7, 9},
          p.dimer_length_nm);
  v.field({"radius_nm", "nm", "protofilament radius of the 13-protofilament lattice (Chrétien & Wade 1991: 10.9)", 8,
           14},
          p.radius_nm);
  v.field({"seam", "", "one A-type seam (true) or a seamless lattice where one exists"}, p.seam);
  v.field({"noise_amplitude_nm", "nm", "low-frequency bending of the tube (paper Fig. 8b); 0 = straight", 0, 100},
          p.noise_amplitude_nm);
  v.field({"noise_frequency_per_um", "1/um", "bending noise cells per um of arc length", 0, 1000},
          p.noise_frequency_per_um);
  v.field({"compaction", "", "lay the plus-end region with the longer GTP dimer repeat"}, p.compaction);
  v.field({"gtp_dimer_length_nm", "nm", "dimer repeat of the expanded GTP-like lattice (check)", 7, 9},
          p.gtp_dimer_length_nm);
  v.field({"gtp_length_nm", "nm", "length of the compacted GTP region at the plus end", 0, 1e6}, p.gtp_length_nm);
}

}  // namespace tubule
