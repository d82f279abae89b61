#include "racsim/design/objective.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/sweep/bound.h"

namespace racsim::design {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

bool parse_double(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && std::isfinite(v);
}

/// sqrt(mean of squares) of a per-joint metric.
double rms_over_joints(const JVec& v) { return v.size() ? std::sqrt(v.squaredNorm() / static_cast<double>(v.size())) : 0.0; }

double weight_of(const std::vector<double>& w, int i, int n, const char* flag) {
  if (w.size() == 1) return w[0];
  if (static_cast<int>(w.size()) != n)
    throw InputError(std::string(flag) + ": " + std::to_string(w.size()) + " values, the plant has " + std::to_string(n) +
                     " joints (give one value or one per joint)");
  return w[static_cast<std::size_t>(i)];
}

}  // namespace

const std::vector<std::string>& objective_terms() {
  static const std::vector<std::string> t{"max_abs_e",       "rms_e",           "max_abs_u",      "rms_u",
                                          "quadratic",       "force_error_max", "force_error_rms", "free_error_max",
                                          "free_error_rms",  "impact_peak",     "contact_losses"};
  return t;
}

double Objective::value(const sim::Metrics& m) const {
  double sum = 0;
  for (const auto& t : terms) {
    double v = 0;
    if (t.name == "max_abs_e") v = m.max_abs_e.size() ? m.max_abs_e.maxCoeff() : 0.0;
    else if (t.name == "rms_e") v = rms_over_joints(m.rms_e);
    else if (t.name == "max_abs_u") v = m.max_abs_u.size() ? m.max_abs_u.maxCoeff() : 0.0;
    else if (t.name == "rms_u") v = rms_over_joints(m.rms_u);
    else if (t.name != "quadratic") {  // a contact metric
      if (!m.contact) throw InputError("objective term " + t.name + ": a contact metric, the plant has no environment");
      sim::for_each_metric(m, [&](const char* name, int, bool, const char*, const double* x) {
        if (t.name == name) v = std::isnan(*x) ? HUGE_VAL : *x;  // NaN: never in contact with a force direction
      });
    } else {
      for (int i = 0; i < m.dof; ++i)
        v += weight_of(Q, i, m.dof, "--Q") * m.int_e2(i) + weight_of(R, i, m.dof, "--R") * m.int_u2(i);
    }
    sum += t.weight * v;
  }
  return sum;
}

std::string Objective::text() const {
  std::vector<std::string> parts;
  bool quadratic = false;
  for (const auto& t : terms) {
    parts.push_back(format_number(t.weight) + "*" + t.name);
    quadratic = quadratic || t.name == "quadratic";
  }
  std::string s = join(parts, " + ");
  if (quadratic) {
    std::vector<std::string> q, r;
    for (double x : Q) q.push_back(format_number(x));
    for (double x : R) r.push_back(format_number(x));
    s += "; Q = " + join(q, ",") + "; R = " + join(r, ",");
  }
  return s;
}

Objective parse_objective(const std::string& text) {
  Objective o;
  const std::string& rest = text;
  const std::string flag = "--objective " + text;
  // The next '+' that separates terms (not the sign of an exponent: 1e+3*rms_u).
  auto next_plus = [&rest](std::size_t from) {
    for (auto p = rest.find('+', from); p != std::string::npos; p = rest.find('+', p + 1)) {
      const bool exponent = p >= 2 && (rest[p - 1] == 'e' || rest[p - 1] == 'E') &&
                            (std::isdigit(static_cast<unsigned char>(rest[p - 2])) || rest[p - 2] == '.');
      if (!exponent) return p;
    }
    return std::string::npos;
  };
  std::size_t start = 0;
  while (true) {
    const auto plus = next_plus(start);
    const std::string term = trim(rest.substr(start, plus == std::string::npos ? std::string::npos : plus - start));
    if (term.empty()) throw InputError(flag + ": empty term (expected e.g. rms_e + 0.1*max_abs_e)");
    Objective::Term t;
    const auto star = term.find('*');
    t.name = trim(star == std::string::npos ? term : term.substr(star + 1));
    if (star != std::string::npos && !parse_double(trim(term.substr(0, star)), t.weight))
      throw InputError(flag + ": the weight of \"" + term + "\" is not a number");
    if (!(t.weight >= 0)) throw InputError(flag + ": the weight of \"" + term + "\" must be >= 0");
    const auto& names = objective_terms();
    if (std::find(names.begin(), names.end(), t.name) == names.end()) {
      std::string msg = flag + ": unknown term \"" + t.name + "\" (expected " + join(names, ", ") + ")";
      const std::string close = closest_match(t.name, names);
      if (!close.empty()) msg += "; did you mean \"" + close + "\"?";
      throw InputError(msg);
    }
    o.terms.push_back(t);
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  return o;
}

std::vector<double> parse_weights(const std::string& flag, const std::string& text) {
  std::vector<double> w;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    const std::string item = trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    double v = 0;
    if (!parse_double(item, v) || v < 0)
      throw InputError(flag + " " + text + ": expected numbers >= 0, one or one per joint (e.g. 1 or 1,0.5)");
    w.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return w;
}

Aggregate parse_aggregate(const std::string& s) {
  if (s == "worst") return Aggregate::worst;
  if (s == "mean") return Aggregate::mean;
  throw InputError("--aggregate " + s + ": expected worst or mean");
}

const char* aggregate_name(Aggregate a) { return a == Aggregate::worst ? "worst" : "mean"; }

std::string Constraints::text() const {
  std::vector<std::string> c{"completes"};
  if (saturated_max) c.push_back("saturated <= " + format_number(*saturated_max));
  if (drift_max) c.push_back("drift <= " + format_number(*drift_max));
  return join(c, "; ");
}

namespace {

/// x/(1 + x) of the relative excess of value over limit (0 when within).
double excess(double value, std::optional<double> limit) {
  if (!limit || value <= *limit) return 0;
  if (!std::isfinite(value)) return 1;
  const double x = (value - *limit) / std::max(*limit, 1e-12);
  return x / (1 + x);
}

double member_violation(const sweep::RunOutcome& o, const Constraints& c) {
  using sweep::RunStatus;
  if (o.status == RunStatus::failed || o.status == RunStatus::timed_out) return 2;
  if (o.status == RunStatus::diverged) return 1 + 1 / (1 + std::max(0.0, o.diverged_time));
  return excess(o.metrics.saturated, c.saturated_max) + excess(o.metrics.drift, c.drift_max);
}

}  // namespace

Score score(const std::vector<sweep::RunOutcome>& members, const Objective& obj, const Constraints& c, Aggregate a) {
  Score s;
  if (members.empty()) throw std::logic_error("score: no member runs");
  bool all_completed = true;
  double worst_v = 0, sum_v = 0, worst_j = -HUGE_VAL, sum_j = 0, sum_sat = 0, sum_drift = 0;
  for (const auto& o : members) {
    const double v = member_violation(o, c);
    worst_v = std::max(worst_v, v);
    sum_v += v;
    if (o.status != sweep::RunStatus::completed) {
      all_completed = false;
      if (s.reason.empty()) s.reason = "seed " + std::to_string(o.seed) + ": " + (o.reason.empty() ? run_status_name(o.status) : o.reason);
      continue;
    }
    const double j = obj.value(o.metrics);
    worst_j = std::max(worst_j, j);
    sum_j += j;
    sum_sat += o.metrics.saturated;
    sum_drift += o.metrics.drift;
    if (a == Aggregate::worst && s.reason.empty() && v > 0)
      s.reason = "seed " + std::to_string(o.seed) + ": " + sweep::unbounded_reason(o, c.drift_max, c.saturated_max);
  }
  const double n = static_cast<double>(members.size());
  if (all_completed) s.objective = a == Aggregate::worst ? worst_j : sum_j / n;
  if (a == Aggregate::worst) {
    s.violation = worst_v;
  } else if (!all_completed) {
    s.violation = sum_v / n;
  } else {  // the constraints on the means
    sweep::RunOutcome mean;
    mean.status = sweep::RunStatus::completed;
    mean.metrics.saturated = sum_sat / n;
    mean.metrics.drift = sum_drift / n;
    s.violation = member_violation(mean, c);
    if (s.violation > 0) s.reason = "mean over the seeds: " + sweep::unbounded_reason(mean, c.drift_max, c.saturated_max);
  }
  s.feasible = s.violation == 0;
  if (s.feasible) s.reason.clear();
  return s;
}

bool better(const Score& a, const Score& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) return a.objective < b.objective;
  return a.violation < b.violation;
}

}  // namespace racsim::design
