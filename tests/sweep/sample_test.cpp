// Sampling beyond grids against the properties that define each design: a Latin hypercube puts
// one point in each of the N cells of every key; the first 2^k Sobol' points stratify every key
// into 2^k cells and the first two keys' square into every elementary box of area 2^-k (a
// (0, k, 2)-net, Sobol 1967); the same seed gives the same bits; the correlation ratio of an
// additive function of uniform inputs is its first-order Sobol index (a²/(a² + b²) for a x + b y)
// up to the binning's bias.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "racsim/core/error.h"
#include "racsim/sweep/sample.h"

namespace racsim::sweep {
namespace {

// Every key's coordinate has exactly one point in each of the n cells [c/n, (c+1)/n).
void expect_stratified(const std::vector<std::vector<double>>& u, std::size_t n, std::size_t d, const char* what) {
  for (std::size_t j = 0; j < d; ++j) {
    std::set<std::size_t> cells;
    for (const auto& p : u) {
      ASSERT_GE(p[j], 0.0);
      ASSERT_LT(p[j], 1.0);
      cells.insert(static_cast<std::size_t>(p[j] * static_cast<double>(n)));
    }
    EXPECT_EQ(cells.size(), n) << what << ": key " << j;
  }
}

TEST(Sample, LatinHypercubeHasOnePointInEveryCellOfEveryKey) {
  for (std::size_t n : {1u, 7u, 100u}) expect_stratified(unit_sample(SampleMethod::lhs, n, 4, 99), n, 4, "lhs");
}

TEST(Sample, SobolPointsStratifyEveryKeyAndFormA0k2NetInTheFirstTwo) {
  const std::size_t k = 8, n = std::size_t{1} << k;
  const auto u = unit_sample(SampleMethod::sobol, n, kSobolMaxKeys, 0);
  expect_stratified(u, n, kSobolMaxKeys, "sobol");
  for (std::size_t a = 0; a <= k; ++a) {  // boxes 2^-a by 2^-(k-a): one point each
    std::set<std::pair<std::size_t, std::size_t>> boxes;
    for (const auto& p : u)
      boxes.insert({static_cast<std::size_t>(p[0] * std::ldexp(1.0, static_cast<int>(a))),
                    static_cast<std::size_t>(p[1] * std::ldexp(1.0, static_cast<int>(k - a)))});
    EXPECT_EQ(boxes.size(), n) << "boxes of 2^-" << a << " x 2^-" << k - a;
  }
  // The first points of the first two keys, by hand from the direction numbers: 0, 1/2, 3/4, 1/4.
  EXPECT_EQ(u[1][0], 0.5);
  EXPECT_EQ(u[2][0], 0.75);
  EXPECT_EQ(u[3][0], 0.25);
  EXPECT_EQ(u[1][1], 0.5);
  EXPECT_EQ(u[2][1], 0.25);
  EXPECT_EQ(u[3][1], 0.75);
  EXPECT_THROW(unit_sample(SampleMethod::sobol, 4, kSobolMaxKeys + 1, 0), InputError);
}

TEST(Sample, TheSameSeedGivesTheSameBitsAndAnotherSeedOtherPoints) {
  for (SampleMethod m : {SampleMethod::lhs, SampleMethod::random}) {
    const auto a = unit_sample(m, 50, 3, 5), b = unit_sample(m, 50, 3, 5), c = unit_sample(m, 50, 3, 6);
    EXPECT_EQ(a, b) << sample_method_name(m);
    EXPECT_NE(a, c) << sample_method_name(m);
  }
  // The first random coordinate of seed 5: fixed by splitmix64 alone (no library distribution),
  // so a change of compiler or standard library cannot move it.
  const auto r = unit_sample(SampleMethod::random, 1, 1, 5);
  std::uint64_t z = 5;
  z += 0x9e3779b97f4a7c15ULL;
  std::uint64_t x = z;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  x ^= x >> 31;
  EXPECT_EQ(r[0][0], static_cast<double>(x >> 11) * 0x1.0p-53);
}

TEST(Sample, RangesMapTheUnitCoordinateLinearlyOrInLog) {
  const SampleRange lin = parse_range("controller.lambda=lin(2,10)"), lg = parse_range("controller.feedback.K1=log(10,1000)");
  EXPECT_EQ(lin.path, "controller.lambda");
  EXPECT_DOUBLE_EQ(lin.value(0.25), 4.0);
  EXPECT_DOUBLE_EQ(lg.value(0.5), 100.0);
  EXPECT_DOUBLE_EQ(lg.value(0.0), 10.0);
  for (const char* bad : {"K=lin(2,1)", "K=log(0,5)", "K=lin(1,2,3)", "K=sin(1,2)", "=lin(1,2)", "K=lin(a,2)"})
    EXPECT_THROW(parse_range(bad), InputError) << bad;
  const auto axes = sample_axes({lin, lg}, SampleMethod::lhs, 10, 1);
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_TRUE(axes[0].zipped && axes[1].zipped);
  EXPECT_EQ(axes[1].values.size(), 10u);
  try {
    parse_sample_method("sobel");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean \"sobol\""), std::string::npos) << e.what();
  }
}

TEST(Sample, CorrelationRatiosAreTheFirstOrderIndicesOfAnAdditiveFunction) {
  // y = 3 u0 + 1 u1 (+ 0 u2): first-order indices 9/10, 1/10, 0. With B equal cells the binned
  // mean keeps (1 − 1/B²) of a linear term's variance; the sample's own error is ~1/sqrt(N).
  const std::size_t n = 4096;
  const auto u = unit_sample(SampleMethod::sobol, n, 3, 0);
  std::vector<double> y;
  for (const auto& p : u) y.push_back(3 * p[0] + p[1]);
  const int bins = 16;
  const auto eta = correlation_ratios(u, y, bins);
  const double keep = 1 - 1.0 / (bins * bins);
  EXPECT_NEAR(eta[0], 0.9 * keep, 0.01);
  EXPECT_NEAR(eta[1], 0.1 * keep, 0.01);
  EXPECT_NEAR(eta[2], 0.0, 0.01);
  // Non-finite outcomes (a diverged run's metric) are left out; a constant y explains nothing.
  y[5] = std::nan("");
  EXPECT_NEAR(correlation_ratios(u, y, bins)[0], 0.9 * keep, 0.01);
  EXPECT_TRUE(std::isnan(correlation_ratios(u, std::vector<double>(n, 1.0), bins)[0]));
}

}  // namespace
}  // namespace racsim::sweep
