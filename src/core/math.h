// Vector and quaternion types used everywhere in tubule, and small helpers on them.
// Positions are in nanometres unless a name says otherwise; angles are radians inside the code.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <numbers>

namespace tubule {

using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Quat = glm::quat;  // w, x, y, z; unit length when it stands for a rotation
using DVec3 = glm::dvec3;

inline constexpr double kPi = std::numbers::pi;

constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

template <class T>
constexpr T clamp01(T x) {
  return x < T(0) ? T(0) : (x > T(1) ? T(1) : x);
}

// Hermite smoothstep on [0, 1]: zero slope at both ends.
template <class T>
constexpr T smoothstep01(T x) {
  x = clamp01(x);
  return x * x * (T(3) - T(2) * x);
}

}  // namespace tubule
