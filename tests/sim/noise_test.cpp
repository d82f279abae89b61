// Noise: the generator against published reference vectors, the portable log
// against libm, uniform range and Gaussian moments, and stored reference values
// of racsim's own streams (bit-reproducibility across compilers and runs).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "racsim/sim/noise.h"

namespace racsim::sim {
namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(Noise, Splitmix64MatchesItsPublishedReference) {
  // Reference outputs of splitmix64 for seed 1234567 (Vigna's splitmix64.c).
  std::uint64_t z = 1234567;
  const std::uint64_t ref[] = {6457827717110365317ULL, 3203168211198807973ULL, 9817491932198370423ULL,
                               4593380528125082431ULL, 16408922859458223821ULL};
  for (auto r : ref) EXPECT_EQ(NoiseStream::splitmix64(z), r);
}

TEST(Noise, Xoshiro256StarStarMatchesItsDefinition) {
  // State {1, 2, 3, 4}: first output rotl(2·5, 7)·9 = 11520, then 0, 1509978240, ...
  const std::uint64_t s[4] = {1, 2, 3, 4};
  NoiseStream n = NoiseStream::from_state(s);
  EXPECT_EQ(n.next_u64(), 11520ULL);
  EXPECT_EQ(n.next_u64(), 0ULL);
  EXPECT_EQ(n.next_u64(), 1509978240ULL);
  EXPECT_EQ(n.next_u64(), 1215971899390074240ULL);
}

// Distance in units in the last place of b.
double ulps(double a, double b) { return std::abs(a - b) / (std::nextafter(std::abs(b), HUGE_VAL) - std::abs(b)); }

TEST(Noise, PortableLogAgreesWithLibmWithinTwoUlp) {
  for (double x = 1e-300; x < 1e300; x *= 1.7) EXPECT_LE(ulps(portable_log(x), std::log(x)), 2.0) << x;
  for (double x = 0.0137; x < 2.0; x += 0.0137) EXPECT_LE(ulps(portable_log(x), std::log(x)), 2.0) << x;
  EXPECT_EQ(portable_log(1.0), 0.0);
  EXPECT_TRUE(std::isnan(portable_log(-1.0)));
}

TEST(Noise, UniformStaysInRangeWithTheRightMoments) {
  NoiseStream n(42);
  double sum = 0, sum2 = 0, lo = 1, hi = -1;
  const int N = 200000;
  for (int i = 0; i < N; ++i) {
    const double u = n.uniform(5e-4) / 5e-4;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
    sum2 += u * u;
  }
  EXPECT_GE(lo, -1.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(sum / N, 0.0, 0.01);
  EXPECT_NEAR(sum2 / N, 1.0 / 3, 0.005);
}

TEST(Noise, GaussianMoments) {
  NoiseStream n(7);
  double sum = 0, sum2 = 0, sum4 = 0;
  const int N = 200000;
  for (int i = 0; i < N; ++i) {
    const double g = n.gaussian(1.0);
    sum += g;
    sum2 += g * g;
    sum4 += g * g * g * g;
  }
  EXPECT_NEAR(sum / N, 0.0, 0.01);
  EXPECT_NEAR(sum2 / N, 1.0, 0.015);
  EXPECT_NEAR(sum4 / N, 3.0, 0.1);
}

TEST(Noise, StreamsEqualStoredReferenceBits) {
  // Recorded once (identical from g++ -O0, g++ -O2 and clang++ -O2); any change of generator, seeding or transform breaks this.
  NoiseStream u(1);
  const std::uint64_t uref[] = {0x3f2a98ed462cf12fULL, 0x3ef56de9d4155937ULL, 0x3f136d263b6cb687ULL,
                                0xbf1c7cd066a57a3eULL, 0x3f29d835b3821e4eULL, 0xbf375bde721062eaULL};
  for (auto r : uref) EXPECT_EQ(bits(u.uniform(5e-4)), r);
  NoiseStream g(1);
  const std::uint64_t gref[] = {0x3ffe267c87ac62ebULL, 0x3fc84abd879d0e18ULL, 0x3ff4d55c9633557cULL,
                                0xbffe8d0b0399ee9cULL, 0x3fdc0d732ae4b3ddULL, 0xbfe95abea9281847ULL};
  for (auto r : gref) EXPECT_EQ(bits(g.gaussian(1.0)), r);
}

}  // namespace
}  // namespace racsim::sim
