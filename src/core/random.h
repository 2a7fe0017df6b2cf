// Counter-based random streams: every random number in tubule is a pure function of
// (scene seed, object id, instance id, purpose, counter), so a scene gives bit-identical output
// for any thread count and evaluation order, and never depends on the clock (DESIGN.md).
//
// The mixer is SplitMix64 (Steele, Lea & Flood 2014), whose output over consecutive counters passes
// BigCrush; the key is folded in with one mixing round per field so nearby keys are unrelated.
#pragma once

#include "core/math.h"

#include <cmath>
#include <cstdint>

namespace tubule {

constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// What a stream is used for, so two uses by the same instance never share numbers.
enum class Purpose : std::uint32_t {
  Generic = 0,
  Scatter = 1,      // initial random placement
  Brownian = 2,     // free-molecule motion noise
  Timing = 3,       // instance-dependent timing
  Transition = 4,   // instance-dependent transition functions
  FiberWalk = 5,    // fiber random walk
  FiberMotion = 6,  // fiber displacement over time
  Lattice = 7,      // lattice perturbation
  Dynamics = 8,     // stochastic dynamic instability
  Cap = 9,          // cap generator noise
  Render = 10,      // pixel sampling
};

// stream_key in two parts, for a loop over many instances of one object (the renderer's pixels): the
// prefix folds in the seed and the object once.
constexpr std::uint64_t stream_prefix(std::uint64_t seed, std::uint64_t object) {
  return splitmix64(splitmix64(seed) ^ object);
}
constexpr std::uint64_t stream_key_from(std::uint64_t prefix, std::uint64_t instance, Purpose purpose) {
  return splitmix64(splitmix64(prefix ^ instance) ^ static_cast<std::uint64_t>(purpose));
}

constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint64_t object, std::uint64_t instance,
                                   Purpose purpose) {
  return stream_key_from(stream_prefix(seed, object), instance, purpose);
}

// A stream of random numbers: cheap to create, copyable, fully determined by its key.
class RandomStream {
 public:
  constexpr RandomStream() = default;  // key 0 (a placeholder to assign a keyed stream to)
  constexpr explicit RandomStream(std::uint64_t key) : key_(key) {}
  RandomStream(std::uint64_t seed, std::uint64_t object, std::uint64_t instance, Purpose purpose)
      : key_(stream_key(seed, object, instance, purpose)) {}

  constexpr std::uint64_t next_u64() { return splitmix64(key_ + 0xD1B54A32D192ED03ull * ++counter_); }
  // Passes over n numbers, as n draws whose values are not needed would.
  constexpr void skip(std::uint64_t n) { counter_ += n; }
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n).
  std::uint64_t below(std::uint64_t n) { return static_cast<std::uint64_t>(uniform() * static_cast<double>(n)); }
  // Standard normal (Box-Muller; one value per call, the partner is discarded to stay stateless).
  double normal() {
    double u1 = 1.0 - uniform();  // (0, 1]
    double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }
  // Exponential with the given rate (mean 1/rate).
  double exponential(double rate) { return -std::log(1.0 - uniform()) / rate; }
  // Uniform direction on the unit sphere.
  DVec3 unit_vector() {
    double z = uniform(-1.0, 1.0);
    double phi = uniform(0.0, 2.0 * kPi);
    double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
  // Uniformly distributed rotation (Shoemake 1992).
  Quat rotation() {
    double u1 = uniform(), u2 = uniform() * 2.0 * kPi, u3 = uniform() * 2.0 * kPi;
    double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    return Quat(static_cast<float>(a * std::sin(u2)), static_cast<float>(a * std::cos(u2)),
                static_cast<float>(b * std::sin(u3)), static_cast<float>(b * std::cos(u3)));
  }

 private:
  std::uint64_t key_ = 0;
  std::uint64_t counter_ = 0;
};

}  // namespace tubule
