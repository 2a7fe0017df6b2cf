#include "core/transform.h"

#include <cmath>

namespace tubule {

Quat slerp_shortest(const Quat& a, const Quat& b_in, float i) {
  if (i <= 0.0f) return a;
  float d = glm::dot(a, b_in);
  Quat b = d < 0.0f ? -b_in : b_in;  // the short arc
  if (i >= 1.0f) return b;
  d = std::fabs(d);
  if (d > 0.9995f) {
    // Nearly parallel: sin(theta) ~ 0, normalised lerp is accurate to float precision here.
    return glm::normalize(a * (1.0f - i) + b * i);
  }
  float theta = std::acos(d);
  float s = std::sin(theta);
  float wa = std::sin((1.0f - i) * theta) / s;
  float wb = std::sin(i * theta) / s;
  return glm::normalize(a * wa + b * wb);
}

Transform mix(const Transform& a, const Transform& b, float i) {
  if (i <= 0.0f) return a;
  if (i >= 1.0f) return {b.position, glm::dot(a.rotation, b.rotation) < 0.0f ? -b.rotation : b.rotation};
  return {a.position + (b.position - a.position) * i, slerp_shortest(a.rotation, b.rotation, i)};
}

Quat rotation_between(const Vec3& from, const Vec3& to) {
  float d = glm::dot(from, to);
  if (d < -0.999999f) {
    // Opposite: any axis perpendicular to `from` will do.
    Vec3 axis = glm::cross(Vec3(1, 0, 0), from);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(Vec3(0, 1, 0), from);
    return axis_angle(glm::normalize(axis), static_cast<float>(kPi));
  }
  Vec3 c = glm::cross(from, to);
  return glm::normalize(Quat(1.0f + d, c.x, c.y, c.z));
}

Quat axis_angle(const Vec3& axis, float angle) {
  float h = 0.5f * angle;
  float s = std::sin(h);
  return Quat(std::cos(h), axis.x * s, axis.y * s, axis.z * s);
}

}  // namespace tubule
