// sincos2 (core/sincos2.h) against long double's sinl and cosl, an independent and more precise
// reference (64-bit significands): within 2 units in the last place everywhere on |x| ≤ 10^3
// (1.55 measured over 6·10^6 angles), half a unit on average; the libm fallback beyond.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "racsim/core/sincos2.h"

namespace racsim {
namespace {

// |got − want| in units in the last place of the double nearest to want.
double ulps(double got, long double want) {
  const double w = std::fabs(static_cast<double>(want));
  const double ulp = std::nextafter(w, INFINITY) - w;
  return static_cast<double>(fabsl(static_cast<long double>(got) - want)) / ulp;
}

struct Errors {
  double worst = 0, sum = 0;
  long n = 0;
  void add(double a, double s, double c) {
    for (double e : {ulps(s, sinl(a)), ulps(c, cosl(a))}) {
      worst = std::max(worst, e);
      sum += e;
      ++n;
    }
  }
};

Errors measure(double range, int pairs, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> d(-range, range);
  Errors e;
  for (int i = 0; i < pairs; ++i) {
    const double a = d(g), b = d(g);
    double s[2], c[2];
    sincos2(a, b, s, c);
    e.add(a, s[0], c[0]);
    e.add(b, s[1], c[1]);
  }
  return e;
}

TEST(Sincos2, WithinTwoUlpOfLongDoubleOnAJointsRange) {
  const Errors e = measure(10, 200000, 1);
  EXPECT_LT(e.worst, 2.0);
  EXPECT_LT(e.sum / static_cast<double>(e.n), 0.5);
  EXPECT_GT(e.worst, 0.5);  // it is not libm's (nor exact): the measure can see a difference
}

TEST(Sincos2, WithinTwoUlpUpToTheFallback) {
  const Errors e = measure(1000, 200000, 2);
  EXPECT_LT(e.worst, 2.0);
  EXPECT_LT(e.sum / static_cast<double>(e.n), 0.5);
}

TEST(Sincos2, QuadrantsAndTheirEdges) {
  // Multiples of π/4 (the edges between quadrants and the middle of each) and the doubles next to
  // multiples of π, where the sine is tiny and only the three-part π/2 keeps its digits.
  Errors e;
  for (int k = -400; k <= 400; ++k) {
    const double x = k * (3.141592653589793 / 4);
    for (double a : {x, std::nextafter(x, 10.0 * k + 1), std::nextafter(x, -10.0 * k - 1)}) {
      double s[2], c[2];
      sincos2(a, -a, s, c);
      e.add(a, s[0], c[0]);
      e.add(-a, s[1], c[1]);
    }
  }
  EXPECT_LT(e.worst, 2.0);
}

TEST(Sincos2, LanesAreIndependentAndExactAtZero) {
  double s[2], c[2], s2[2], c2[2];
  sincos2(0.7, -2.9, s, c);
  sincos2(0.7, 123.4, s2, c2);
  EXPECT_EQ(std::memcmp(&s[0], &s2[0], sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&c[0], &c2[0], sizeof(double)), 0);
  sincos2(0.0, 1e-300, s, c);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(s[1], 1e-300);
  EXPECT_EQ(c[1], 1.0);
}

TEST(Sincos2, LargeAndNonFiniteAnglesAreLibms) {
  double s[2], c[2];
  sincos2(1e6, -3e4, s, c);
  EXPECT_EQ(s[0], std::sin(1e6));
  EXPECT_EQ(c[0], std::cos(1e6));
  EXPECT_EQ(s[1], std::sin(-3e4));
  EXPECT_EQ(c[1], std::cos(-3e4));
  sincos2(NAN, INFINITY, s, c);
  EXPECT_TRUE(std::isnan(s[0]) && std::isnan(c[0]) && std::isnan(s[1]) && std::isnan(c[1]));
}

}  // namespace
}  // namespace racsim
