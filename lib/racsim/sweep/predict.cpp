#include "racsim/sweep/predict.h"

#include <atomic>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <thread>

#include "racsim/core/strings.h"

namespace racsim::sweep {

PredictCriterion predict_criterion(const std::string& name) {
  if (name == "lyapunov") return PredictCriterion::lyapunov;
  if (name == "frozen") return PredictCriterion::frozen;
  throw std::invalid_argument("expected lyapunov or frozen, found \"" + name + "\"");
}
const char* predict_criterion_name(PredictCriterion c) { return c == PredictCriterion::lyapunov ? "lyapunov" : "frozen"; }

double predicted_margin(const analysis::Analysis& a, PredictCriterion c) {
  if (a.diverged) return -HUGE_VAL;  // a nominal run that diverged is unstable by either criterion
  if (c == PredictCriterion::frozen) {
    if (a.frozen.empty()) return -HUGE_VAL;  // nothing analysed: not shown stable
    for (const auto& p : a.frozen)
      if (std::isnan(p.rho)) return -HUGE_VAL;
    return 1.0 - a.rho_max;
  }
  if (a.all_neutral_of_k) return -HUGE_VAL;
  return -a.largest_non_neutral;
}

namespace {

PredictRow predict_point(const BoundSpec& spec, std::size_t point, PredictCriterion c,
                         const analysis::AnalyzeOptions& opt) {
  PredictRow row;
  auto margin_at = [&](double v) {
    SweepSpec one = spec.sweep;
    one.seeds = 0;
    for (const auto& p : spec.params) one.sets.push_back(p + "=" + format_number(v));
    const sim::Scenario s = scenario_of(one, point);
    analysis::AnalyzeOptions o = opt;
    if (c == PredictCriterion::frozen) o.frozen_points = 1 << 30;  // every hyperperiod: an episode is not missed
    else o.frozen = false;
    const analysis::Analysis a = analysis::analyze(s, o);
    ++row.analyses;
    row.plant_steps += a.plant_steps;
    return predicted_margin(a, c);
  };
  double lo = spec.lo, hi = spec.hi;
  row.margin_lo = margin_at(lo);
  row.margin_hi = margin_at(hi);
  const bool s_lo = row.margin_lo > 0, s_hi = row.margin_hi > 0;
  if (s_lo == s_hi) {
    row.note = std::string(s_lo ? "stable" : "unstable") + " over [" + format_number(spec.lo) + ", " +
               format_number(spec.hi) + "] (" + predict_criterion_name(c) + ")";
    return row;
  }
  // Bisect, in log when asked, until the bracket is within rtol of its end.
  while (std::abs(hi - lo) > spec.rtol * std::abs(hi)) {
    const double mid = spec.log ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
    if (mid <= std::min(lo, hi) || mid >= std::max(lo, hi)) break;
    if ((margin_at(mid) > 0) == s_lo) lo = mid;
    else hi = mid;
  }
  row.stable = s_lo ? lo : hi;
  row.unstable = s_lo ? hi : lo;
  row.critical = spec.log ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
  return row;
}

}  // namespace

std::vector<PredictRow> predict_bounds(const BoundSpec& spec, PredictCriterion c, const analysis::AnalyzeOptions& opt,
                                       int jobs) {
  const std::size_t n = spec.sweep.grid.size();
  std::vector<PredictRow> rows(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) {
      try {
        rows[i] = predict_point(spec, i, c, opt);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return rows;
}

}  // namespace racsim::sweep
