// Reading a scene for a subcommand: warnings go to stderr (unless quiet), errors propagate.
#pragma once

#include "commands.h"
#include "scene/scene_io.h"

#include <fmt/format.h>

#include <cstdio>

namespace tubule::cli {

inline tubule::Scene load_scene(const std::string& path, const GlobalOptions& global) {
  SceneReadResult r = read_scene_file(path);
  if (!global.quiet)
    for (const auto& w : r.warnings) fmt::print(stderr, "warning: {}\n", w.to_string());
  return r.scene;
}

}  // namespace tubule::cli
