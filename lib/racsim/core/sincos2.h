#pragma once
// The sines and cosines of two angles at once, in the two lanes of one SIMD register (GCC's
// vector extensions: SSE2 on x86-64, NEON on AArch64, plain scalar code elsewhere), for the
// two-link arm's plant, which needs both angles' pairs at every evaluation (docs/performance.md).
//
//   x = k π/2 + r, k = round(2x/π), |r| ≤ π/4 (+ rounding), r from π/2 in three parts (Cody and
//   Waite: the first two with 33 bits, so k·P1 and k·P2 are exact for |k| < 2^20);
//   sin r, cos r by their Taylor series to r^17 and r^18 (the next terms are below 10^-19 on
//   |r| ≤ π/4), then the quadrant k mod 4 swaps and negates them.
//
// Only correctly rounded IEEE operations (the project compiles with -ffp-contract=off): the same
// bits with any compiler and CPU. Within 1.6 units in the last place of the exact values on
// |x| ≤ 10^3 (tests/core/sincos2_test.cpp measures it against long double; libm's are within
// one); |x| > 10^3 and non-finite angles go to std::sin and std::cos.

#include <cmath>
#include <cstdint>
#include <cstring>

namespace racsim {

namespace detail {
using V2d = double __attribute__((vector_size(16)));
using V2i = std::int64_t __attribute__((vector_size(16)));
}  // namespace detail

/// s = (sin a, sin b), c = (cos a, cos b).
inline void sincos2(double a, double b, double s[2], double c[2]) {
  using detail::V2d;
  using detail::V2i;
  constexpr double kMax = 1e3;
  if (!(std::abs(a) <= kMax && std::abs(b) <= kMax)) {  // large or not finite (NaN fails the test)
    s[0] = std::sin(a), c[0] = std::cos(a), s[1] = std::sin(b), c[1] = std::cos(b);
    return;
  }
  constexpr double kTwoOverPi = 0.6366197723675814;
  constexpr double kP1 = 0x1.921fb54400000p+0, kP2 = 0x1.0b4611a600000p-34, kP3 = 0x1.3198a2e037073p-69;
  constexpr double kShift = 0x1.8p52;  // adding it rounds to an integer, kept in the low bits
  const V2d x = {a, b};
  const V2d shifted = x * kTwoOverPi + kShift;
  const V2d k = shifted - kShift;
  V2i q;
  std::memcpy(&q, &shifted, sizeof q);  // the low bits of the mantissa: k mod 2^51
  const V2d r = ((x - k * kP1) - k * kP2) - k * kP3;
  const V2d z = r * r;
  // sin r = r + r z (−1/3! + z (1/5! − ...)), cos r = 1 − z/2 + z² (1/4! − z (1/6! − ...)).
  V2d ps = z * (1.0 / 355687428096000.0) + (-1.0 / 1307674368000.0);
  ps = ps * z + (1.0 / 6227020800.0);
  ps = ps * z + (-1.0 / 39916800.0);
  ps = ps * z + (1.0 / 362880.0);
  ps = ps * z + (-1.0 / 5040.0);
  ps = ps * z + (1.0 / 120.0);
  ps = ps * z + (-1.0 / 6.0);
  const V2d sr = r + (r * z) * ps;
  V2d pc = z * (-1.0 / 6402373705728000.0) + (1.0 / 20922789888000.0);
  pc = pc * z + (-1.0 / 87178291200.0);
  pc = pc * z + (1.0 / 479001600.0);
  pc = pc * z + (-1.0 / 3628800.0);
  pc = pc * z + (1.0 / 40320.0);
  pc = pc * z + (-1.0 / 720.0);
  pc = pc * z + (1.0 / 24.0);
  const V2d cr = (1.0 - 0.5 * z) + (z * z) * pc;
  // Quadrant k mod 4: 0 (s, c), 1 (c, −s), 2 (−s, −c), 3 (−c, s).
  const V2i odd = (q & 1) != 0;  // lanes of all ones where k is odd
  V2i si, ci;
  std::memcpy(&si, &sr, sizeof si);
  std::memcpy(&ci, &cr, sizeof ci);
  V2i sin_bits = (ci & odd) | (si & ~odd), cos_bits = (si & odd) | (ci & ~odd);
  const V2i sign = {INT64_MIN, INT64_MIN};
  sin_bits ^= ((q & 2) != 0) & sign;
  cos_bits ^= (((q + 1) & 2) != 0) & sign;
  V2d sv, cv;
  std::memcpy(&sv, &sin_bits, sizeof sv);
  std::memcpy(&cv, &cos_bits, sizeof cv);
  s[0] = sv[0], s[1] = sv[1], c[0] = cv[0], c[1] = cv[1];
}

}  // namespace racsim
