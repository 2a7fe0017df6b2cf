// Checks that span several keys of a scene (single keys are checked against their ranges by the reader).
#include "scene/locations.h"
#include "scene/render_params.h"

#include <cmath>

namespace tubule {

void validate_scene(const Scene& scene, const SceneLocations& where, std::vector<Diagnostic>& errors,
                    std::vector<Diagnostic>& warnings) {
  auto err = [&](const std::string& path, std::string msg) { errors.push_back({where.at(path), std::move(msg)}); };
  auto warn = [&](const std::string& path, std::string msg) { warnings.push_back({where.at(path), std::move(msg)}); };

  if (!scene.molecule.structure.empty() && resolve_data_path(scene.molecule.structure, where.file).empty()) {
    err("molecule.structure", fmt::format("'molecule.structure' = \"{}\": file not found (looked for it as given, beside "
                                          "the scene and in $TUBULE_DATA_DIR)",
                                          scene.molecule.structure));
  }
  if (!scene.assembly) {
    errors.push_back({{where.file, 1, 1}, "the scene has nothing to animate: add an [assembly] table"});
    return;
  }
  const AssemblyParams& a = *scene.assembly;
  if (a.states.size() < 2) {
    err("assembly", fmt::format("'assembly' needs at least two [[assembly.state]] tables, found {}", a.states.size()));
    return;
  }
  if (a.transitions.size() + 1 != a.states.size()) {
    err("assembly", fmt::format("'assembly' has {} states and so needs {} [[assembly.transition]] tables, found {}",
                                a.states.size(), a.states.size() - 1, a.transitions.size()));
    return;
  }
  double previous_end = 0.0;
  for (std::size_t n = 0; n < a.transitions.size(); ++n) {
    const TransitionParams& t = a.transitions[n];
    std::string p = fmt::format("assembly.transition[{}]", n);
    if (!(t.end_s >= t.start_s)) {
      err(p + ".end_s", fmt::format("'{}.end_s' = {} must not be before start_s = {}", p, t.end_s, t.start_s));
    }
    if (t.order != StagingOrder::Together && t.travel_s > t.end_s - t.start_s) {
      err(p + ".travel_s", fmt::format("'{}.travel_s' = {} is longer than the transition window end_s - start_s = {}",
                                       p, t.travel_s, t.end_s - t.start_s));
    }
    if (n > 0 && t.start_s < previous_end) {
      err(p + ".start_s", fmt::format("'{}.start_s' = {} is before the previous transition ends ({} s): transitions "
                                      "must follow one another",
                                      p, t.start_s, previous_end));
    }
    if (t.end_s > scene.scene.duration_s) {
      warn(p + ".end_s", fmt::format("'{}.end_s' = {} s is after the end of the animation (scene.duration_s = {} s)",
                                     p, t.end_s, scene.scene.duration_s));
    }
    previous_end = t.end_s;
  }
}

}  // namespace tubule
