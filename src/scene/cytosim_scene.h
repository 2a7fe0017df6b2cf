// A scene's Cytosim source ([fibers] source = "cytosim"): the report files its keys name, found as data
// files are (render_params.h resolve_data_path: as given, beside the scene, then in $TUBULE_DATA_DIR), and
// the reading settings. Used by build_model and by validation (which reports the same errors at the key).
#pragma once

#include "fiber/cytosim.h"
#include "fiber/fiber_params.h"

#include <string>

namespace tubule {

CytosimSettings cytosim_settings(const FiberNetworkParams& p);

// Reads cytosim_report (and cytosim_end_report when given). Throws InputError: a file that is not found
// (naming the key and where it was looked for), or the report's own errors at file:line.
CytosimReport load_cytosim_report(const FiberNetworkParams& p, const std::string& scene_source);
// Its two steps, for validation to tell which key an error is about: the points report alone, then the
// end report's states added (nothing when cytosim_end_report is empty).
CytosimReport load_cytosim_points_report(const FiberNetworkParams& p, const std::string& scene_source);
void add_cytosim_end_report(const FiberNetworkParams& p, const std::string& scene_source, CytosimReport& report);

}  // namespace tubule
