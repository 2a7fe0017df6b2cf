// A rigid transform (position in nm + unit quaternion) and the interpolation the framework uses:
// mix = lerp for positions and shortest-arc slerp for rotations (paper section 3, Eq. 1).
#pragma once

#include "core/math.h"

namespace tubule {

struct Transform {
  Vec3 position{0.0f};                    // nm
  Quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // unit quaternion (w, x, y, z)

  Vec3 apply(const Vec3& p) const { return position + rotation * p; }
  // this * other: first `other`, then `this` (names read a_from_b = a_from_c * c_from_b).
  Transform operator*(const Transform& other) const {
    return {position + rotation * other.position, rotation * other.rotation};
  }
  Transform inverse() const {
    Quat inv = glm::conjugate(rotation);
    return {inv * -position, inv};
  }
};

// Spherical interpolation along the shorter of the two arcs between a and b (q and -q are the same
// rotation). Returns exactly a at i <= 0 and exactly b (sign-matched to a) at i >= 1. Unit length in,
// unit length out.
Quat slerp_shortest(const Quat& a, const Quat& b, float i);

// Linear interpolation of positions, shortest-arc slerp of rotations. mix(a, b, 0) == a exactly;
// mix(a, b, 1) == b exactly (up to the sign of the quaternion, which is the same rotation).
Transform mix(const Transform& a, const Transform& b, float i);

// Rotation taking unit vector `from` onto unit vector `to` along the shortest arc.
Quat rotation_between(const Vec3& from, const Vec3& to);

// Rotation of `angle` radians about unit `axis`.
Quat axis_angle(const Vec3& axis, float angle);

}  // namespace tubule
