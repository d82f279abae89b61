// Blocks of the composite law: their outputs written out by hand from the
// equations of SPEC 3 and the discrete semantics of SPEC 8.
#include <gtest/gtest.h>

#include "racsim/control/blocks.h"
#include "racsim/control/controller.h"
#include "racsim/model/rigid_arm.h"

#include <complex>
#include <random>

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
  FeedforwardBlock b(model::TwoLinkRegressors().make("coupled7"), 0.0, std::move(filters), true);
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

// ---- identities of the chapter 3-5 blocks -------------------------------------------------

namespace racsim::control {
namespace {

std::vector<Signals> random_signals(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  std::vector<Signals> out;
  double y1 = 0, y2 = 0;
  for (int k = 0; k < n; ++k) {
    // A random walk with jumps: broadband, as the error of a noisy run.
    y1 = 0.9 * y1 + 0.3 * N(rng);
    y2 = 0.7 * y2 + 0.5 * N(rng);
    Signals s = sample(k * 0.002, 1, 1, 0, 0);
    s.y = Vec2(y1, y2);
    out.push_back(s);
  }
  return out;
}

TEST(AdaptiveFeedback, ChapterThreeAndFourFormsGiveTheSameInput) {
  AdaptiveFeedbackConfig ch4;
  ch4.Pf = Diag(std::vector<double>{20, 15});
  ch4.K3 = Diag(std::vector<double>{400, 250});
  ch4.P4 = Diag(std::vector<double>{0.5, 2});
  AdaptiveFeedbackConfig ch3;  // ǎ = 1, b̌ = P_f, b̂ = P4, â = K3²/P4
  ch3.a_check = Diag(1.0);
  ch3.b_check = Diag(std::vector<double>{20, 15});
  ch3.a_hat = Diag(std::vector<double>{400.0 * 400 / 0.5, 250.0 * 250 / 2});
  ch3.b_hat = Diag(std::vector<double>{0.5, 2});
  const double T = 0.002;
  const auto g4 = ch4.gains(2), g3 = ch3.gains(2);
  AdaptiveFeedbackBlock b4(1, g4.cz, g4.bz, g4.ch, g4.bh, T), b3(1, g3.cz, g3.bz, g3.ch, g3.bh, T);
  // Chapter 4 written out directly: Y_f' + P_f Y_f = P_f Y, h' + P4 h = K3 Y_f y, u = K3 Y_f h.
  TustinFilter<Vec2> Yf(Vec2(20, 15), Vec2(20, 15), T, Vec2::Zero()), h(Vec2(400, 250), Vec2(0.5, 2), T, Vec2::Zero());
  for (const auto& s : random_signals(3000, 1)) {
    const Vec2 u4 = b4.update(s), u3 = b3.update(s);
    const Vec2 yf = Yf.update(s.y);
    const Vec2 direct = Vec2(400, 250).cwiseProduct(yf).cwiseProduct(h.update(yf.cwiseProduct(s.y)));
    EXPECT_LT((u4 - u3).cwiseAbs().maxCoeff(), 1e-12 * (1 + u4.cwiseAbs().maxCoeff()));
    EXPECT_LT((u4 - direct).cwiseAbs().maxCoeff(), 1e-12 * (1 + u4.cwiseAbs().maxCoeff()));
  }
}

TEST(AdaptiveFeedback, IsPassive) {
  // Appendix 3.C: ∫ yᵀ z F̂[y z] ≥ 0 for any y (F̂ positive real; Tustin keeps it so).
  AdaptiveFeedbackBlock b(1, Vec2(400, 20), Vec2(20, 20), Vec2(1e7, 1e5), Vec2(3, 0.5), 0.002);
  double integral = 0;
  for (const auto& s : random_signals(20000, 2)) {
    integral += s.y.dot(b.update(s)) * 0.002;
    ASSERT_GE(integral, -1e-9);
  }
  EXPECT_GT(integral, 0);
}

struct Ofilter {
  double K1, beta, gamma, delta;
};

TEST(FeedbackFilter, IsPassive) {
  // Appendix 3.B: ∫ yᵀ O y ≥ 0 for O = K1 δ (s + β)/((s + γ)(s + δ)), δ > β ≥ γ ≥ 0.
  for (const Ofilter o : {Ofilter{360, 5, 2, 100}, Ofilter{105, 10, 0, 50}, Ofilter{360, 3, 1, HUGE_VAL}}) {
    FeedbackFilterBlock b(Vec2::Constant(o.K1), Vec2::Constant(o.beta), Vec2::Constant(o.gamma),
                          Vec2::Constant(o.delta), 0.002);
    double integral = 0;
    for (const auto& s : random_signals(20000, 3)) {
      integral += s.y.dot(b.update(s)) * 0.002;
      ASSERT_GE(integral, -1e-9) << o.beta << " " << o.gamma << " " << o.delta;
    }
    EXPECT_GT(integral, 0);
  }
}

TEST(FeedbackFilter, SinusoidalSteadyStateIsTheWarpedFrequencyResponse) {
  const double T = 0.002, K1 = 360, beta = 8, gamma = 2, delta = 60, w = 40;
  FeedbackFilterBlock b(Vec2::Constant(K1), Vec2::Constant(beta), Vec2::Constant(gamma), Vec2::Constant(delta), T);
  const std::complex<double> s(0, 2 / T * std::tan(w * T / 2));
  const std::complex<double> H = K1 * delta * (s + beta) / ((s + gamma) * (s + delta));
  double max_err = 0;
  for (int k = 0; k < 20000; ++k) {
    Signals sg;
    sg.y = Vec2::Constant(std::sin(w * k * T));
    const double u = b.update(sg)(0);
    if (k > 15000) max_err = std::max(max_err, std::abs(u - std::abs(H) * std::sin(w * k * T + std::arg(H))));
  }
  EXPECT_LT(max_err, 1e-8 * std::abs(H));
}

TEST(FeedbackFilter, GammaEqualsBetaWithInfiniteDeltaIsThePlainGain) {
  FeedbackConfig c;
  c.K1 = Diag(std::vector<double>{360, 105});
  c.beta = c.gamma = Diag(5.0);
  EXPECT_TRUE(c.plain_gain(2));
  FeedbackFilterBlock b(Vec2(360, 105), Vec2::Constant(5), Vec2::Constant(5), Vec2::Constant(HUGE_VAL), 0.002);
  for (const auto& s : random_signals(500, 4))
    EXPECT_LT((b.update(s) - Vec2(360, 105).cwiseProduct(s.y)).cwiseAbs().maxCoeff(), 1e-9);
  c.delta = Diag(100.0);
  EXPECT_FALSE(c.plain_gain(2));
}

TEST(ModelFeedback, IsMbarTimesRhoY) {
  // With x̄ = the true parameters, [W(q, q', 0, ρ y) − W(q, q', 0, 0)] x̄ = M(q) ρ y.
  const model::RigidArm arm(model::PlantConfig{}, model::DisturbanceConfig{});
  for (const char* reg : {"coupled7", "jointwise10"}) {
    auto W = model::TwoLinkRegressors().make(reg);
    const int m = W->size();
    const model::ParamVec xt = W->true_parameters({arm.x(), {}, {}}), zero = model::ParamVec::Zero(m);
    std::vector<AdaptationFilter> f;
    f.emplace_back(AdaptationLaw::sigma, zero, zero, zero, zero, 0.01, xt);  // P = 0: x̄ stays x_true
    FeedforwardBlock ff(model::TwoLinkRegressors().make(reg), 15, std::move(f), true, true);
    ModelFeedbackBlock mf(&ff, model::TwoLinkRegressors().make(reg), 15);
    for (const auto& s : random_signals(50, 7)) {
      Signals sg = s;
      sg.q = Vec2(0.3 + s.y(0), -0.7 + s.y(1));
      sg.qd = Vec2(s.y(1), s.y(0));
      const Vec2 want = arm.mass(sg.q) * (15 * sg.y);
      EXPECT_LT((mf.update(sg) - want).cwiseAbs().maxCoeff(), 1e-9 * (1 + want.cwiseAbs().maxCoeff())) << reg;
      // ... and the two parts add up to the unsplit W(σ'' + ρ y) x̄.
      FeedforwardBlock whole_ff = [&] {
        std::vector<AdaptationFilter> g;
        g.emplace_back(AdaptationLaw::sigma, zero, zero, zero, zero, 0.01, xt);
        return FeedforwardBlock(model::TwoLinkRegressors().make(reg), 15, std::move(g), true, false);
      }();
      const Vec2 sum = ff.update(sg) + mf.update(sg);
      const Vec2 whole = whole_ff.update(sg);
      EXPECT_LT((sum - whole).cwiseAbs().maxCoeff(), 1e-9 * (1 + whole.cwiseAbs().maxCoeff())) << reg;
    }
  }
}

TEST(Adaptation, DeadzoneLeaksFollowTheirDefinitions) {
  model::ParamVec P(3), zero = model::ParamVec::Zero(3), xs(3), p5(3), x0(3);
  P << 1, 1, 1;
  xs << 2, 2, 2;
  p5 << 0.5, 0.5, 0.5;
  x0 << 0, 0, 0;
  model::ParamVec x(3);
  x << 1.0, -3.0, 2.5;
  const AdaptationFilter abs(AdaptationLaw::deadzone_abs, P, zero, xs, p5, 0.01, x0);
  const AdaptationFilter pos(AdaptationLaw::deadzone_pos, P, zero, xs, p5, 0.01, x0);
  const auto la = abs.leak(x), lp = pos.leak(x);
  EXPECT_EQ(la(0), 0.0);                 // |1| < 2
  EXPECT_DOUBLE_EQ(la(1), 0.5 * (3 - 2));  // (4.4.19): p5 (|x| − x*)
  EXPECT_DOUBLE_EQ(la(2), 0.5 * 0.5);
  EXPECT_EQ(lp(0), 0.0);                 // 0 < 1 < 2
  EXPECT_EQ(lp(1), 0.5);                 // (4.4.20): negative, outside
  EXPECT_EQ(lp(2), 0.5);
}

TEST(Adaptation, SigmaLawIsTheTustinFilter) {
  model::ParamVec P(2), P2(2), x0(2), zero = model::ParamVec::Zero(2);
  P << 20, 5;
  P2 << 0.1, 0;
  x0 << 1, -1;
  AdaptationFilter a(AdaptationLaw::sigma, P, P2, zero, zero, 0.01, x0);
  TustinFilter<model::ParamVec> t(P, P2, 0.01, x0);
  std::mt19937 rng(9);
  std::normal_distribution<double> N(0, 1);
  for (int k = 0; k < 1000; ++k) {
    model::ParamVec g(2);
    g << N(rng), N(rng);
    EXPECT_LT((a.update(g) - t.update(g)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Adaptation, ChapterThreeFilterFjIsAnExtraEstimate) {
  // F_j = a b/(s + b) on Wᵀy is x̄_j' + b x̄_j = a b Wᵀy: P = a b, P2 = b.
  ExtraAdaptationConfig e;
  e.a = Diag(3.0);
  e.b = Diag(std::vector<double>{2, 4, 6, 8, 10, 12, 14});
  const auto [P, P2] = e.gains();
  EXPECT_EQ(P.values, (std::vector<double>{6, 12, 18, 24, 30, 36, 42}));
  EXPECT_EQ(P2.values, e.b.values);
}

}  // namespace
}  // namespace racsim::control
