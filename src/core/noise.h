// Value noise as the paper uses it (sections 5.1-5.3): random values on an integer lattice,
// linearly interpolated, in 1, 2 or 3 dimensions, with a frequency and an amplitude.
// The 2D form maps (position along a microtubule, time). Values are in [-amplitude, amplitude].
// Lattice values are counter-based (core/random.h): the noise is a pure function of key and input.
#pragma once

#include "core/math.h"

#include <cstdint>

namespace tubule {

enum class NoiseInterp {
  Linear,  // the paper's choice: continuous, piecewise linear
  Smooth,  // smoothstep weights: continuous first derivative
};

// Lattice noise in [-1, 1] at integer-lattice coordinates (no interpolation).
float lattice_value(std::uint64_t key, std::int64_t x, std::int64_t y = 0, std::int64_t z = 0);

float value_noise_1d(std::uint64_t key, double x, NoiseInterp interp = NoiseInterp::Linear);
float value_noise_2d(std::uint64_t key, double x, double y, NoiseInterp interp = NoiseInterp::Linear);
float value_noise_3d(std::uint64_t key, double x, double y, double z,
                     NoiseInterp interp = NoiseInterp::Linear);

// A noise channel with its own frequencies (per unit of each input) and amplitude.
struct ValueNoise2D {
  std::uint64_t key = 0;
  double frequency_x = 1.0;  // lattice cells per unit of x
  double frequency_y = 1.0;  // lattice cells per unit of y
  double amplitude = 1.0;
  NoiseInterp interp = NoiseInterp::Linear;

  float operator()(double x, double y) const {
    return static_cast<float>(amplitude) * value_noise_2d(key, x * frequency_x, y * frequency_y, interp);
  }
};

// Three independent 2D channels giving a displacement vector (each in [-1, 1], 21 bits per lattice value).
Vec3 vector_noise_2d(std::uint64_t key, double x, double y, NoiseInterp interp = NoiseInterp::Linear);
// Three independent 1D channels giving a displacement vector.
Vec3 vector_noise_1d(std::uint64_t key, double x, NoiseInterp interp = NoiseInterp::Linear);

}  // namespace tubule
