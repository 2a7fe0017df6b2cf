#include "scene/scene.h"

#include <cmath>

namespace tubule {

std::int64_t Scene::frame_count() const {
  return static_cast<std::int64_t>(std::floor(scene.duration_s * scene.fps + 1e-9)) + 1;
}

double Scene::frame_time(std::int64_t frame) const { return static_cast<double>(frame) / scene.fps; }

}  // namespace tubule
