#include "scene/cytosim_scene.h"

#include "core/error.h"
#include "scene/render_params.h"

#include <fmt/format.h>

namespace tubule {
namespace {

std::filesystem::path found(const std::string& name, const char* key, const std::string& scene_source) {
  if (name.empty()) throw InputError({}, fmt::format("'fibers.{}' is required for source = \"cytosim\"", key));
  std::filesystem::path p = resolve_data_path(name, scene_source);
  if (p.empty())
    throw InputError({}, fmt::format("'fibers.{}' = \"{}\": not found (looked for as given, beside the scene and in "
                                     "$TUBULE_DATA_DIR)",
                                     key, name));
  return p;
}

}  // namespace

CytosimSettings cytosim_settings(const FiberNetworkParams& p) {
  return {p.cytosim_unit_nm, p.cytosim_time_scale, p.cytosim_frame_interval_s, p.cytosim_classes};
}

CytosimReport load_cytosim_points_report(const FiberNetworkParams& p, const std::string& scene_source) {
  return read_cytosim_points(found(p.cytosim_report, "cytosim_report", scene_source));
}

void add_cytosim_end_report(const FiberNetworkParams& p, const std::string& scene_source, CytosimReport& report) {
  if (!p.cytosim_end_report.empty())
    read_cytosim_ends(found(p.cytosim_end_report, "cytosim_end_report", scene_source), report);
}

CytosimReport load_cytosim_report(const FiberNetworkParams& p, const std::string& scene_source) {
  CytosimReport r = load_cytosim_points_report(p, scene_source);
  add_cytosim_end_report(p, scene_source, r);
  return r;
}

}  // namespace tubule
