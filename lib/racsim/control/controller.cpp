#include "racsim/control/controller.h"

#include <cmath>
#include <stdexcept>

namespace racsim::control {

// ---- Named schemes and their thesis defaults -------------------------------

std::vector<std::string> scheme_names() { return {"pd", "pid", "slotine_li", "composite"}; }

std::vector<std::string> scheme_sections(const std::string& name) {
  if (name == "pd") return {"feedback"};
  if (name == "pid") return {"feedback", "integral"};
  if (name == "slotine_li") return {"feedforward", "adaptation", "feedback"};
  return {"feedforward", "adaptation", "feedback", "integral"};
}

ControllerConfig ControllerConfig::preset(const std::string& name) {
  ControllerConfig c;
  c.scheme = name;
  auto& tasks = c.tasks;
  auto& feedback = c.feedback;
  auto& feedforward = c.feedforward;
  auto& adaptation = c.adaptation;
  auto& integral = c.integral;
  // Both thesis timings start from single timing, 2 ms, one-sample delay (SPEC 2).
  tasks["feedback"] = TaskConfig{0.002, 1};
  if (name == "pd") {
    feedback = FeedbackConfig{"feedback", Diag(std::vector<double>{600, 225})};  // ch. 5 PD
  } else if (name == "pid") {
    feedback = FeedbackConfig{"feedback", Diag(std::vector<double>{400, 150})};  // ch. 4-5 K1
    integral = IntegralConfig{};  // K2 has no thesis value: required
  } else if (name == "slotine_li") {
    tasks["feedforward"] = TaskConfig{0.002, 1};
    feedforward = FeedforwardConfig{};
    adaptation = AdaptationConfig{Diag(20.0), Diag(0.0)};                       // ch. 3: P = 20 I
    feedback = FeedbackConfig{"feedback", Diag(std::vector<double>{360, 105})};  // ch. 3: α
  } else {  // composite: blocks exactly as given; a feedforward task is predefined
    tasks["feedforward"] = TaskConfig{0.002, 1};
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

std::unique_ptr<Controller> build_controller(const ControllerConfig& cfg) {
  auto c = std::make_unique<Controller>();
  c->lambda = cfg.lambda.expand<Vec2>(kJoints);
  c->prestart = cfg.prestart;
  auto task_of = [&](const std::string& name) -> Task& {
    for (auto& t : c->tasks)
      if (t.name == name) return t;
    const TaskConfig* tc = cfg.tasks.find(name);
    if (!tc) throw std::invalid_argument("unknown task: " + name);
    c->tasks.push_back(Task{name, tc->period, tc->delay_samples, {}});
    return c->tasks.back();
  };
  // Order inside a task: feedforward, feedback, integral (sums commute; the order
  // only fixes the layout of the logged parts).
  if (cfg.feedforward) {
    const auto& ff = *cfg.feedforward;
    Task& t = task_of(ff.task);
    auto W = model::make_regressor(ff.regressor);
    const int m = W->size();
    if (ff.x0.kind != InitialEstimate::Kind::values)
      throw std::invalid_argument("build_controller: x0 must be resolved to values");
    model::ParamVec x0(m);
    for (int i = 0; i < m; ++i) x0(i) = ff.x0.values.at(i);
    t.blocks.push_back(std::make_unique<FeedforwardBlock>(
        std::move(W), ff.rho, cfg.adaptation->P.expand<model::ParamVec>(m),
        cfg.adaptation->P2.expand<model::ParamVec>(m), x0, t.period));
  }
  if (cfg.feedback) {
    Task& t = task_of(cfg.feedback->task);
    t.blocks.push_back(std::make_unique<FeedbackGainBlock>(cfg.feedback->K1.expand<Vec2>(kJoints)));
  }
  if (cfg.integral) {
    Task& t = task_of(cfg.integral->task);
    t.blocks.push_back(std::make_unique<IntegralBlock>(cfg.integral->K2.expand<Vec2>(kJoints),
                                                       cfg.integral->P3.expand<Vec2>(kJoints), t.period));
  }
  return c;
}

}  // namespace racsim::control
