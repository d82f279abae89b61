#include "racsim/control/controller.h"

#include "racsim/control/force_blocks.h"
#include "racsim/model/serial_description.h"

#include <cmath>
#include <stdexcept>

namespace racsim::control {

// ---- Derived gains -----------------------------------------------------------------

std::pair<Diag, Diag> ExtraAdaptationConfig::gains() const {
  if (a.empty()) return {P, P2};
  // F_j = a b/(s + b): P = a b, P2 = b (a and b scalars or per parameter).
  const std::size_t n = std::max(a.values.size(), b.values.size());
  std::vector<double> p(n), p2(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double ai = a.values.size() == 1 ? a.values[0] : a.values.at(i);
    const double bi = b.values.size() == 1 ? b.values[0] : b.values.at(i);
    p[i] = ai * bi;
    p2[i] = bi;
  }
  return {Diag(p), Diag(p2)};
}

AdaptiveFeedbackConfig::Gains AdaptiveFeedbackConfig::gains(int n) const {
  auto v = [n](const std::optional<Diag>& d) { return d->expand<JVec>(n); };
  if (Pf) {  // chapters 4-6: ǎ = 1, b̌ = P_f, b̂ = P4, â b̂ = K3²
    const JVec K3v = v(K3);
    return {v(Pf), v(Pf), K3v.cwiseProduct(K3v), v(P4)};
  }
  return {v(a_check).cwiseProduct(v(b_check)), v(b_check), v(a_hat).cwiseProduct(v(b_hat)), v(b_hat)};
}

bool FeedbackConfig::plain_gain(int n) const {
  const JVec b = beta.expand<JVec>(n), g = gamma.expand<JVec>(n), d = delta.expand<JVec>(n);
  return b == g && d.array().isInf().all();
}

// ---- Named schemes and their thesis defaults -------------------------------

std::vector<std::string> scheme_names() {
  return {"pd",        "pid",  "slotine_li", "two_norm", "robust",   "decentralized", "composite", "str", "mrac",
          "flexible", "hybrid", "adaptive_hybrid", "impedance", "admittance"};
}

std::vector<std::string> scheme_sections(const std::string& name) {
  if (name == "pd") return {"feedback"};
  if (name == "pid") return {"feedback", "integral"};
  if (name == "slotine_li") return {"feedforward", "adaptation", "feedback"};
  if (name == "two_norm") return {"feedforward", "adaptation", "extra_adaptation", "feedback", "adaptive_feedback"};
  if (name == "decentralized") return {"feedforward", "adaptation", "feedback", "integral", "adaptive_feedback"};
  if (name == "str") return {"str"};
  if (name == "flexible")
    return {"feedforward", "adaptation", "extra_adaptation", "feedback", "integral", "adaptive_feedback", "flexibility"};
  if (name == "mrac") return {"mrac"};
  if (name == "hybrid") return {"feedforward", "adaptation", "task_space", "task_motion", "force"};
  if (name == "adaptive_hybrid") return {"feedforward", "adaptation", "feedback", "task_space", "force"};
  if (name == "impedance") return {"feedforward", "adaptation", "task_space", "impedance"};
  if (name == "admittance") return {"feedforward", "adaptation", "task_space", "admittance"};
  return {"feedforward", "adaptation", "extra_adaptation", "feedback",   "integral",  "adaptive_feedback",
          "flexibility", "task_space", "task_motion",      "force",      "impedance", "admittance"};
}

namespace {
FeedbackConfig gain(double k1, double k2) { return FeedbackConfig{"feedback", Diag(std::vector<double>{k1, k2})}; }
AdaptiveFeedbackConfig ch4_block() {  // K3 = 400 I, P_f = 20 I, P4 = 0.5 I (ch. 4-5)
  AdaptiveFeedbackConfig b;
  b.Pf = Diag(20.0);
  b.K3 = Diag(400.0);
  b.P4 = Diag(0.5);
  return b;
}
}  // namespace

ControllerConfig ControllerConfig::preset(const std::string& name) {
  ControllerConfig c;
  c.scheme = name;
  if (name == "str") {  // chapter 2: discrete by design, u_i applied at t_i
    c.tasks["control"] = TaskConfig{0.01, 0};
    c.str = StrConfig{};
    return c;
  }
  if (name == "mrac") {  // chapter 2: a continuous design, sampled fast
    c.tasks["control"] = TaskConfig{0.001, 1};
    c.mrac = MracConfig{};
    return c;
  }
  // Single timing, 2 ms, one-sample delay (SPEC 2); ch. 4 runs its feedforward at 10 ms.
  c.tasks["feedback"] = TaskConfig{0.002, 1};
  if (name == "pd") {
    c.feedback = gain(600, 225);  // ch. 5 PD
  } else if (name == "pid") {
    c.feedback = gain(400, 150);  // ch. 4-5 K1
    c.integral = IntegralConfig{};  // K2 has no thesis value: required
  } else if (name == "slotine_li" || name == "two_norm") {
    c.tasks["feedforward"] = TaskConfig{0.002, 1};
    c.feedforward = FeedforwardConfig{};
    c.adaptation = AdaptationConfig{};
    c.adaptation->P = Diag(20.0);  // ch. 3: P = 20 I
    c.feedback = gain(360, 105);   // ch. 3: α
    if (name == "two_norm") {      // ch. 3 present scheme, single timing
      c.feedforward->rho = 80;
      AdaptiveFeedbackConfig b;
      b.a_check = Diag(20.0);
      b.b_check = Diag(20.0);
      b.a_hat = Diag(1e7 / 3);
      b.b_hat = Diag(3.0);
      c.adaptive_feedback.push_back(b);
    }
  } else if (name == "robust") {  // ch. 4 present scheme (σ-modification), dual timing
    c.tasks["feedforward"] = TaskConfig{0.010, 1};
    c.feedforward = FeedforwardConfig{};
    c.feedforward->rho = 15;
    c.feedforward->x0.kind = InitialEstimate::Kind::fraction_of_true;  // "around 1/4 - 1/2 of the true values"
    c.feedforward->x0.values = {0.5, 0.25};
    c.feedforward->x0.cyclic = true;
    c.adaptation = AdaptationConfig{};
    c.adaptation->P = Diag(800.0);
    c.adaptation->P2 = Diag(0.005);
    c.feedback = gain(400, 150);
    c.adaptive_feedback.push_back(ch4_block());
  } else if (name == "flexible") {  // ch. 6 case A (Kc = 100 I): triple timing 1 / 2 / 10 ms
    c.tasks["flexibility"] = TaskConfig{0.001, 1};
    c.tasks["feedforward"] = TaskConfig{0.010, 1};
    c.feedforward = FeedforwardConfig{};
    c.feedforward->rho = 15;
    c.feedforward->x0.kind = InitialEstimate::Kind::fraction_of_true;
    c.feedforward->x0.values = {0.5, 0.25};
    c.feedforward->x0.cyclic = true;
    c.adaptation = AdaptationConfig{};
    c.adaptation->P = Diag(500.0);
    c.adaptation->P2 = Diag(0.005);
    c.feedback = gain(720, 840);
    AdaptiveFeedbackConfig b = ch4_block();
    b.K3 = Diag(150.0);
    c.adaptive_feedback.push_back(b);
    c.flexibility = FlexibilityConfig{};
    c.flexibility->Kcv = Diag(500.0);    // 5 Kc
    c.flexibility->Kcp = Diag(15000.0);  // 150 Kc
    c.flexibility->Knt = Diag(std::vector<double>{12e3, 6e3});
  } else if (name == "adaptive_hybrid") {  // Slotine-Li on the motion directions + the force loop
    c.feedforward = FeedforwardConfig{};
    c.feedforward->task = "feedback";
    c.adaptation = AdaptationConfig{};  // P required
    c.feedback = FeedbackConfig{};      // K1 required
    c.task_space = TaskSpaceConfig{};
    c.task_space->project = true;
    c.force = ForceConfig{};  // Ki required
  } else if (name == "hybrid" || name == "impedance" || name == "admittance") {  // task space: no thesis values
    // Gravity compensated by the model at its true parameters (adapting when adaptation.P > 0).
    c.feedforward = FeedforwardConfig{};
    c.feedforward->task = "feedback";
    c.feedforward->compensate = {"gravity"};
    c.feedforward->x0.kind = InitialEstimate::Kind::true_values;
    c.adaptation = AdaptationConfig{};
    c.adaptation->P = Diag(0.0);
    c.task_space = TaskSpaceConfig{};
    if (name == "hybrid") {
      c.task_motion = TaskMotionConfig{};  // Kp, Kd required
      c.force = ForceConfig{};             // Ki required
    } else if (name == "impedance") {
      c.impedance = ImpedanceConfig{};  // K, D required
    } else {
      c.admittance = AdmittanceConfig{};  // D, K1 required
    }
  } else if (name == "decentralized") {  // ch. 5 present scheme: no W
    c.feedback = gain(400, 150);
    c.adaptive_feedback.push_back(ch4_block());
  } else {  // composite: blocks exactly as given; a feedforward task is predefined
    c.tasks["feedforward"] = TaskConfig{0.002, 1};
  }
  return c;
}

// ---- Controller --------------------------------------------------------------

double Controller::estimate_norm() const {
  double s = 0;
  for (const auto& t : tasks)
    for (const auto& b : t.blocks) s += b->estimate_norm2();
  return std::sqrt(s);
}

const FeedforwardBlock* Controller::feedforward() const {
  for (const auto& t : tasks)
    for (const auto& b : t.blocks)
      if (auto* f = dynamic_cast<const FeedforwardBlock*>(b.get())) return f;
  return nullptr;
}

namespace {
AdaptationLaw law_of(const std::string& n) {
  if (n == "deadzone_abs") return AdaptationLaw::deadzone_abs;
  if (n == "deadzone_pos") return AdaptationLaw::deadzone_pos;
  return AdaptationLaw::sigma;
}
}  // namespace

std::unique_ptr<Controller> build_controller(const ControllerConfig& cfg, int n, const model::RegressorFamily* family) {
  auto c = std::make_unique<Controller>();
  c->lambda = cfg.lambda.expand<JVec>(n);
  c->prestart = cfg.prestart;
  // Tasks are created in order of first use; at an instant where several
  // sample, they run in that order.
  auto task_of = [&](const std::string& name) -> Task& {
    for (auto& t : c->tasks)
      if (t.name == name) return t;
    const TaskConfig* tc = cfg.tasks.find(name);
    if (!tc) throw std::invalid_argument("unknown task: " + name);
    c->tasks.push_back(Task{name, tc->period, tc->delay_samples, {}});
    return c->tasks.back();
  };
  c->tasks.reserve(cfg.tasks.items.size());  // references into tasks stay valid
  if (cfg.feedforward) {
    const auto& ff = *cfg.feedforward;
    const auto& ad = *cfg.adaptation;
    const std::string adapt_task = ad.task.value_or(ff.task);
    // The task that adapts runs first, so the output at a shared instant uses x̄_k.
    Task& ta = task_of(adapt_task);
    Task& t = task_of(ff.task);
    if (!family) throw std::invalid_argument("build_controller: the plant offers no regressors");
    auto W = family->make(ff.regressor);
    const int m = W->size();
    if (ff.x0.kind != InitialEstimate::Kind::values)
      throw std::invalid_argument("build_controller: x0 must be resolved to values");
    model::ParamVec x0(m);
    for (int i = 0; i < m; ++i) x0(i) = ff.x0.values.at(static_cast<std::size_t>(i));
    const model::ParamVec zero = model::ParamVec::Zero(m);
    auto exp = [m](const Diag& d) { return d.empty() ? model::ParamVec::Zero(m) : d.expand<model::ParamVec>(m); };
    std::vector<AdaptationFilter> filters;
    filters.emplace_back(law_of(ad.law), exp(ad.P), exp(ad.P2), exp(ad.x_star), exp(ad.p5), ta.period, x0);
    for (const auto& e : cfg.extra_adaptation) {
      const auto [P, P2] = e.gains();
      filters.emplace_back(AdaptationLaw::sigma, exp(P), exp(P2), zero, zero, ta.period, zero);
    }
    const bool here = adapt_task == ff.task;
    const bool rho_split = ff.rho_task.has_value() && ff.rho > 0;
    auto block = std::make_unique<FeedforwardBlock>(std::move(W), ff.rho, std::move(filters), here, rho_split);
    if (!here) ta.blocks.push_back(std::make_unique<AdaptationBlock>(block.get()));
    if (rho_split) {
      Task& tr = task_of(*ff.rho_task);
      tr.blocks.push_back(std::make_unique<ModelFeedbackBlock>(block.get(), family->make(ff.regressor), ff.rho));
    }
    t.blocks.push_back(std::move(block));
  }
  if (cfg.feedback) {
    const auto& fb = *cfg.feedback;
    Task& t = task_of(fb.task);
    const JVec K1 = fb.K1.expand<JVec>(n);
    if (fb.plain_gain(n))
      t.blocks.push_back(std::make_unique<FeedbackGainBlock>(K1));
    else
      t.blocks.push_back(std::make_unique<FeedbackFilterBlock>(K1, fb.beta.expand<JVec>(n), fb.gamma.expand<JVec>(n),
                                                               fb.delta.expand<JVec>(n), t.period));
  }
  if (cfg.integral) {
    Task& t = task_of(cfg.integral->task);
    t.blocks.push_back(std::make_unique<IntegralBlock>(cfg.integral->K2.expand<JVec>(n),
                                                       cfg.integral->P3.expand<JVec>(n), t.period));
  }
  for (std::size_t j = 0; j < cfg.adaptive_feedback.size(); ++j) {
    const auto& ab = cfg.adaptive_feedback[j];
    Task& t = task_of(ab.task);
    const auto g = ab.gains(n);
    t.blocks.push_back(std::make_unique<AdaptiveFeedbackBlock>(static_cast<int>(j + 1), g.cz, g.bz, g.ch, g.bh,
                                                               t.period));
  }
  if (cfg.task_space_blocks()) {
    const TaskSpaceConfig ts = cfg.task_space.value_or(TaskSpaceConfig{});
    const Eigen::Matrix3d R = model::rpy_rotation(ts.rpy.at(0), ts.rpy.at(1), ts.rpy.at(2));
    const Vec6 s = Eigen::Map<const Vec6>(ts.motion.data());
    auto six = [](const Diag& d) { return d.expand<Vec6>(6); };
    std::vector<std::pair<double, Vec6>> phases;
    for (const auto& p : ts.phases) phases.emplace_back(p.t, Eigen::Map<const Vec6>(p.motion.data()));
    if (const auto& m = cfg.task_motion) {
      auto b = std::make_unique<TaskMotionBlock>(R, s, six(m->Kp), six(m->Kd));
      b->set_phases(phases);
      task_of(m->task).blocks.push_back(std::move(b));
    }
    if (const auto& f = cfg.force) {
      // The estimate first (its task first, or before the force block on a shared one): the force
      // block's gains at a sample use that sample's K_hat.
      StiffnessEstimateBlock* k = nullptr;
      if (const auto& st = f->stiffness) {
        int dir = st->direction.value_or(-1);  // default: the first of x, y, z that is ever a force direction
        for (int i = 0; i < 3 && dir < 0; ++i) {
          if (s(i) == 0) dir = i;
          for (const auto& p : phases)
            if (dir < 0 && p.second(i) == 0) dir = i;
        }
        if (dir < 0) throw std::invalid_argument("force.stiffness: the task frame has no force direction among x, y, z");
        auto est = std::make_unique<StiffnessEstimateBlock>(R, dir, st->K_ref, st->K0 > 0 ? st->K0 : st->K_ref,
                                                            st->forgetting, st->F_min);
        k = est.get();
        task_of(st->task).blocks.push_back(std::move(est));
      }
      Task& t = task_of(f->task);
      auto fb = std::make_unique<ForceBlock>(R, s, Eigen::Map<const Vec6>(f->F_d.data()), six(f->Kf), six(f->Ki),
                                             six(f->Kd), six(f->windup), t.period);
      fb->set_stiffness_estimate(k);
      fb->set_phases(phases);
      t.blocks.push_back(std::move(fb));
    }
    if (const auto& i = cfg.impedance)
      task_of(i->task).blocks.push_back(
          std::make_unique<ImpedanceBlock>(R, six(i->K), six(i->D), Eigen::Map<const Vec6>(i->F_d.data())));
    if (const auto& a = cfg.admittance) {
      Task& t = task_of(a->task);
      t.blocks.push_back(std::make_unique<AdmittanceBlock>(R, six(a->M), six(a->D), six(a->K),
                                                           Eigen::Map<const Vec6>(a->F_d.data()),
                                                           a->K1.expand<JVec>(n), c->lambda, t.period));
    }
  }
  return c;
}

}  // namespace racsim::control
