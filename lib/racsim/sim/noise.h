#pragma once
// Seeded sensor noise, bit-identical with any IEEE-754 compiler and libm.
//
//   generator  xoshiro256** (Blackman & Vigna 2018), state from splitmix64(seed)
//   uniform    u = (next() >> 11) · 2^-53 ∈ [0, 1);  amplitude a: a (2u − 1) ∈ [−a, a)
//   gaussian   Marsaglia's polar method with racsim's own log (exact operations
//              only: frexp, +, −, ·, /, sqrt), standard deviation a
//
// Only integer operations and correctly rounded IEEE arithmetic are used
// (the project compiles with -ffp-contract=off), never std::*_distribution.

#include <cstdint>

namespace racsim::sim {

/// Natural logarithm from exact IEEE operations only (|error| < 2 ulp on (0, ∞)).
double portable_log(double x);

class NoiseStream {
 public:
  explicit NoiseStream(std::uint64_t seed);
  /// A stream with the given generator state (tests against reference vectors).
  static NoiseStream from_state(const std::uint64_t (&state)[4]);
  /// splitmix64: advances z, returns the next output (seeding).
  static std::uint64_t splitmix64(std::uint64_t& z);
  std::uint64_t next_u64();
  /// Uniform on [0, 1) with 53 random bits.
  double uniform01();
  /// Uniform on [−a, a).
  double uniform(double a) { return a * (2.0 * uniform01() - 1.0); }
  /// Normal with mean 0 and standard deviation sd.
  double gaussian(double sd);

 private:
  std::uint64_t s_[4];
  bool have_spare_ = false;
  double spare_ = 0;
};

}  // namespace racsim::sim
