// What a fiber network turned out to be, measured from its fibers: for `tubule fibers` to show a user
// what the scene produced, since walls and masks bend the fibers more than the walk's own persistence
// length says (docs/science.md, "Cell scale").
#pragma once

#include "fiber/network.h"

namespace tubule {

// The apparent persistence length (um) of the fibers at rest: the tangent correlation of a worm-like
// chain in 3D falls as <t(s) . t(s + d)> = exp(-d / Lp) (Doi & Edwards 1986), so Lp is the slope of
// -ln<cos> against d, fitted through the origin over the separations where the correlation is still
// above 0.3 and at least 100 pairs contribute; sampled every `step_nm`. 0 when the fibers are too few
// or too short to tell (or straight: then infinity).
double measured_persistence_length_um(const FiberNetwork& network, double step_nm = 100.0);

}  // namespace tubule
