#include "racsim/sim/noise.h"

#include <cmath>

namespace racsim::sim {

double portable_log(double x) {
  if (!(x > 0)) return x == 0 ? -HUGE_VAL : NAN;
  if (std::isinf(x)) return x;
  // x = m 2^e with m in [1/sqrt2, sqrt2): log x = e ln2 + 2 atanh(s), s = (m − 1)/(m + 1).
  int e = 0;
  double m = std::frexp(x, &e);  // m in [0.5, 1), exact
  if (m < 0.70710678118654752440) {
    m *= 2;  // exact
    e -= 1;
  }
  const double s = (m - 1) / (m + 1);  // |s| < 0.1716
  const double s2 = s * s;
  // atanh(s)/s = Σ s^(2k)/(2k+1); s2 < 0.0295, so 13 terms reach 1e-20.
  double p = 1.0 / 27;
  for (int k = 12; k >= 0; --k) p = p * s2 + 1.0 / (2 * k + 1);
  // ln2 split into a head with trailing zero bits (exact e·ln2_hi) and a tail.
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  return (de * ln2_hi + (2 * s * p + de * ln2_lo));
}

std::uint64_t NoiseStream::splitmix64(std::uint64_t& z) {
  z += 0x9e3779b97f4a7c15ULL;
  std::uint64_t r = z;
  r = (r ^ (r >> 30)) * 0xbf58476d1ce4e5b9ULL;
  r = (r ^ (r >> 27)) * 0x94d049bb133111ebULL;
  return r ^ (r >> 31);
}

namespace {
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

NoiseStream::NoiseStream(std::uint64_t seed) {
  std::uint64_t z = seed;
  for (auto& w : s_) w = splitmix64(z);
}

std::uint64_t NoiseStream::next_u64() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

NoiseStream NoiseStream::from_state(const std::uint64_t (&state)[4]) {
  NoiseStream n(0);
  for (int i = 0; i < 4; ++i) n.s_[i] = state[i];
  return n;
}

double NoiseStream::uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double NoiseStream::gaussian(double sd) {
  if (have_spare_) {
    have_spare_ = false;
    return sd * spare_;
  }
  double v1, v2, w;
  do {
    v1 = 2.0 * uniform01() - 1.0;
    v2 = 2.0 * uniform01() - 1.0;
    w = v1 * v1 + v2 * v2;
  } while (w >= 1.0 || w == 0.0);
  const double f = std::sqrt(-2.0 * portable_log(w) / w);
  spare_ = v2 * f;
  have_spare_ = true;
  return sd * (v1 * f);
}

}  // namespace racsim::sim
