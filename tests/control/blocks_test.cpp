// Blocks of the composite law: their outputs written out by hand from the
// equations of SPEC 3 and the discrete semantics of SPEC 8.
#include <gtest/gtest.h>

#include "racsim/control/blocks.h"
#include "racsim/control/controller.h"

namespace racsim::control {
namespace {

Signals sample(double t, double q1, double q2, double qd1, double qd2) {
  model::Reference ref;
  ref.r = Vec2(std::cos(5 * t), std::cos(3 * t));
  ref.rd = Vec2(-5 * std::sin(5 * t), -3 * std::sin(3 * t));
  ref.rdd = Vec2(-25 * std::cos(5 * t), -9 * std::cos(3 * t));
  return make_signals(t, Vec2(q1, q2), Vec2(qd1, qd2), ref, Vec2(20, 20));
}

TEST(Signals, DefinitionsOfThesis345And347) {
  const Signals s = sample(0.1, 0.9, 0.8, 0.1, -0.2);
  const double e1 = std::cos(0.5) - 0.9, ed1 = -5 * std::sin(0.5) - 0.1;
  EXPECT_DOUBLE_EQ(s.e(0), e1);
  EXPECT_DOUBLE_EQ(s.ed(0), ed1);
  EXPECT_DOUBLE_EQ(s.y(0), ed1 + 20 * e1);
  EXPECT_DOUBLE_EQ(s.sd(0), -5 * std::sin(0.5) + 20 * e1);
  EXPECT_DOUBLE_EQ(s.sdd(0), -25 * std::cos(0.5) + 20 * ed1);
}

TEST(Blocks, FeedbackIsK1y) {
  FeedbackGainBlock b(Vec2(360, 105));
  const Signals s = sample(0.2, 1, 1, 0, 0);
  EXPECT_EQ(b.update(s), Vec2(360 * s.y(0), 105 * s.y(1)));
}

TEST(Blocks, IntegralIsK2TimesTheTustinIntegralOfK2y) {
  const double T = 0.002;
  IntegralBlock b(Vec2(3, 2), Vec2(0, 0), T);
  double f1 = 0, prev = 0;
  for (int k = 0; k < 10; ++k) {
    const Signals s = sample(k * T, 1.0, 1.0, 0.0, 0.0);
    f1 += 3 * T / 2 * (s.y(0) + prev);
    prev = s.y(0);
    EXPECT_NEAR(b.update(s)(0), 3 * f1, 1e-12);
  }
}

TEST(Blocks, FeedforwardAdaptsWithTheCurrentSampleThenOutputsWx) {
  const double T = 0.002, P = 20;
  model::ParamVec x0(7);
  x0 << 1, 2, 3, 4, 5, 6, 7;
  const model::ParamVec zero = model::ParamVec::Zero(7);
  std::vector<AdaptationFilter> filters;
  filters.emplace_back(AdaptationLaw::sigma, model::ParamVec::Constant(7, P), zero, zero, zero, T, x0);
  FeedforwardBlock b(model::make_regressor("coupled7"), 0.0, std::move(filters), true);
  const Signals s = sample(0.01, 0.95, 1.02, 0.3, -0.1);
  model::RegressorMat W(2, 7);
  model::CoupledRegressor7().evaluate(s.q, s.qd, s.sd, s.sdd, W);
  const model::ParamVec x1 = x0 + P * T / 2 * (W.transpose() * s.y);  // previous input 0
  const Vec2 u = b.update(s);
  EXPECT_LT((b.x_bar() - x1).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((u - W * x1).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(b.estimate_norm2(), x1.squaredNorm(), 1e-9);
}

TEST(Schemes, PresetsCarryTheThesisGains) {
  const auto sl = ControllerConfig::preset("slotine_li");
  ASSERT_TRUE(sl.feedforward && sl.adaptation && sl.feedback);
  EXPECT_FALSE(sl.integral);
  EXPECT_EQ(sl.feedback->K1.values, (std::vector<double>{360, 105}));
  EXPECT_EQ(sl.adaptation->P.values, (std::vector<double>{20}));
  const auto pd = ControllerConfig::preset("pd");
  EXPECT_FALSE(pd.feedforward);
  EXPECT_EQ(pd.feedback->K1.values, (std::vector<double>{600, 225}));
}

}  // namespace
}  // namespace racsim::control
