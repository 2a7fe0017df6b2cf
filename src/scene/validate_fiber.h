// Cross-key checks of [cell] and [fibers] (called by validate_scene): the mask file is read here, so an
// unreadable, non-binary or wrongly sized mask is reported at the scene key that names it, and every
// origin point is checked against the compartment at the key that sets it.
#pragma once

#include "scene/locations.h"

namespace tubule {

void validate_fiber_scene(const Scene& scene, const SceneLocations& where, std::vector<Diagnostic>& errors,
                          std::vector<Diagnostic>& warnings);

}  // namespace tubule
