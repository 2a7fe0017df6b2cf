#include "core/noise.h"

#include "core/random.h"

#include <cmath>

namespace tubule {
namespace {

inline float weight(double f, NoiseInterp interp) {
  float w = static_cast<float>(f);
  return interp == NoiseInterp::Smooth ? smoothstep01(w) : w;
}

inline float lerp(float a, float b, float w) { return a + (b - a) * w; }

}  // namespace

float lattice_value(std::uint64_t key, std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint64_t h = splitmix64(key ^ static_cast<std::uint64_t>(x));
  h = splitmix64(h ^ static_cast<std::uint64_t>(y));
  h = splitmix64(h ^ static_cast<std::uint64_t>(z));
  // 24 random bits -> [-1, 1]
  return static_cast<float>(h >> 40) * (2.0f / 16777215.0f) - 1.0f;
}

float value_noise_1d(std::uint64_t key, double x, NoiseInterp interp) {
  double fx = std::floor(x);
  auto ix = static_cast<std::int64_t>(fx);
  float w = weight(x - fx, interp);
  return lerp(lattice_value(key, ix), lattice_value(key, ix + 1), w);
}

float value_noise_2d(std::uint64_t key, double x, double y, NoiseInterp interp) {
  double fx = std::floor(x), fy = std::floor(y);
  auto ix = static_cast<std::int64_t>(fx);
  auto iy = static_cast<std::int64_t>(fy);
  float wx = weight(x - fx, interp), wy = weight(y - fy, interp);
  float a = lerp(lattice_value(key, ix, iy), lattice_value(key, ix + 1, iy), wx);
  float b = lerp(lattice_value(key, ix, iy + 1), lattice_value(key, ix + 1, iy + 1), wx);
  return lerp(a, b, wy);
}

float value_noise_3d(std::uint64_t key, double x, double y, double z, NoiseInterp interp) {
  double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  auto ix = static_cast<std::int64_t>(fx);
  auto iy = static_cast<std::int64_t>(fy);
  auto iz = static_cast<std::int64_t>(fz);
  float wx = weight(x - fx, interp), wy = weight(y - fy, interp), wz = weight(z - fz, interp);
  float c[2];
  for (int k = 0; k < 2; ++k) {
    float a = lerp(lattice_value(key, ix, iy, iz + k), lattice_value(key, ix + 1, iy, iz + k), wx);
    float b = lerp(lattice_value(key, ix, iy + 1, iz + k), lattice_value(key, ix + 1, iy + 1, iz + k), wx);
    c[k] = lerp(a, b, wy);
  }
  return lerp(c[0], c[1], wz);
}

Vec3 vector_noise_2d(std::uint64_t key, double x, double y, NoiseInterp interp) {
  // One hash per lattice point, cut into three 21-bit channels: 8 hashes per vector instead of the 36
  // of three value_noise_2d (most of the free tubulin's cost in the cap generator).
  double fx = std::floor(x), fy = std::floor(y);
  auto ix = static_cast<std::int64_t>(fx);
  auto iy = static_cast<std::int64_t>(fy);
  float wx = weight(x - fx, interp), wy = weight(y - fy, interp);
  auto at = [key](std::int64_t cx, std::int64_t cy) {
    std::uint64_t h = splitmix64(splitmix64(key ^ static_cast<std::uint64_t>(cx)) ^ static_cast<std::uint64_t>(cy));
    constexpr float kScale = 2.0f / 2097151.0f;  // 21 bits -> [-1, 1]
    return Vec3(static_cast<float>(h & 0x1FFFFFu), static_cast<float>((h >> 21) & 0x1FFFFFu),
                static_cast<float>((h >> 42) & 0x1FFFFFu)) * kScale - Vec3(1.0f);
  };
  Vec3 a = glm::mix(at(ix, iy), at(ix + 1, iy), wx);
  Vec3 b = glm::mix(at(ix, iy + 1), at(ix + 1, iy + 1), wx);
  return glm::mix(a, b, wy);
}

Vec3 vector_noise_1d(std::uint64_t key, double x, NoiseInterp interp) {
  return {value_noise_1d(splitmix64(key ^ 1u), x, interp), value_noise_1d(splitmix64(key ^ 2u), x, interp),
          value_noise_1d(splitmix64(key ^ 3u), x, interp)};
}

}  // namespace tubule
