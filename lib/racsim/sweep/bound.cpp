#include "racsim/sweep/bound.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "racsim/core/strings.h"
#include "racsim/sim/ensemble.h"

namespace racsim::sweep {

std::string unbounded_reason(const RunOutcome& o, std::optional<double> drift_max, std::optional<double> saturated_max) {
  if (o.status != RunStatus::completed) return o.reason.empty() ? run_status_name(o.status) : o.reason;
  if (drift_max && !(o.metrics.drift <= *drift_max))
    return "drift " + format_short(o.metrics.drift, 3) + " > " + format_number(*drift_max);
  if (saturated_max && !(o.metrics.saturated <= *saturated_max))
    return "input clipped " + format_short(o.metrics.saturated, 3) + " of the time > " + format_number(*saturated_max);
  return {};
}

std::string unbounded_reason(const RunOutcome& o, const BoundSpec& spec) {
  return unbounded_reason(o, spec, OnsetBounds{spec.u_max.value_or(HUGE_VAL), spec.hf_max.value_or(HUGE_VAL)});
}

namespace {
double largest(const JVec& v, int n) { return n > 0 ? v.head(n).maxCoeff() : 0.0; }
}  // namespace

std::string unbounded_reason(const RunOutcome& o, const BoundSpec& spec, const OnsetBounds& onset) {
  std::string why = unbounded_reason(o, spec.drift_max, spec.saturated_max);
  if (!why.empty()) return why;
  const int n = o.metrics.dof;
  if (onset.u < HUGE_VAL)
    if (const double u = largest(o.metrics.max_abs_u, n); !(u <= onset.u))
      return "max |u| " + format_short(u, 4) + " > " + format_short(onset.u, 4);
  if (onset.hf < HUGE_VAL)
    if (const double hf = largest(o.metrics.hf_u, n); !(hf <= onset.hf))
      return "the input's high-frequency power " + format_short(hf, 4) + " > " + format_short(onset.hf, 4);
  if (spec.losses_max && o.metrics.contact && !(o.metrics.contact_losses <= *spec.losses_max))
    return "contact lost " + format_number(o.metrics.contact_losses) + " times > " + format_number(*spec.losses_max);
  return {};
}

namespace {

/// The search over seeds (bound.h): three bisections per point, on k/N and on the two ends
/// of its Wilson interval, every step's members of every search run in one batch.
std::vector<BoundRow> find_probability_bounds(const BoundSpec& spec, const PoolOptions& pool) {
  const SweepSpec& sw = spec.sweep;
  const std::size_t n = sw.grid.size(), members = sw.seeds;
  const double p = *spec.probability;
  std::vector<BoundRow> rows(n);
  for (std::size_t i = 0; i < n; ++i) rows[i].index = i, rows[i].values = sw.grid.values(i);
  struct Eval {
    std::size_t unbounded = 0;
    std::string reason;  // of the last unbounded member
  };
  using Key = std::pair<std::size_t, double>;  // point, searched value
  std::map<Key, Eval> memo;
  auto evaluate = [&](const std::vector<Key>& wanted) {
    std::vector<Key> todo;
    for (const auto& w : wanted)
      if (!memo.count(w) && std::find(todo.begin(), todo.end(), w) == todo.end()) todo.push_back(w);
    std::vector<std::size_t> idx(todo.size() * members);
    for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    const auto out = run_pool(
        idx,
        [&](std::size_t k) {
          SweepSpec one = sw;
          for (const auto& path : spec.params) one.sets.push_back(path + "=" + format_number(todo[k / members].second));
          return run_point(one, todo[k / members].first * members + k % members);  // member k % N of the point
        },
        pool);
    for (std::size_t k = 0; k < out.size(); ++k) {
      BoundRow& r = rows[todo[k / members].first];
      ++r.runs;
      r.failed += out[k].status == RunStatus::failed || out[k].status == RunStatus::timed_out;
      Eval& e = memo[todo[k / members]];
      if (std::string why = unbounded_reason(out[k], spec); !why.empty()) ++e.unbounded, e.reason = std::move(why);
    }
  };
  // The statistic of search c: k/N, the Wilson interval's upper end, its lower end.
  auto beyond = [&](int c, const Eval& e) {
    if (c == 0) return static_cast<double>(e.unbounded) / static_cast<double>(members) > p;
    const sim::Interval w = sim::wilson_interval(e.unbounded, members);
    return (c == 1 ? w.hi : w.lo) > p;
  };
  struct Search {
    double a = NAN, b = NAN;  // a: the statistic at most p; b: above p
    bool done = true;
  };
  std::vector<std::array<Search, 3>> st(n);
  std::vector<Key> ends;
  for (std::size_t i = 0; i < n; ++i) ends.push_back({i, spec.lo}), ends.push_back({i, spec.hi});
  evaluate(ends);
  const std::string range = "[" + format_number(spec.lo) + ", " + format_number(spec.hi) + "]";
  for (std::size_t i = 0; i < n; ++i) {
    const Eval &elo = memo.at({i, spec.lo}), &ehi = memo.at({i, spec.hi});
    for (int c = 0; c < 3; ++c) {
      const bool blo = beyond(c, elo), bhi = beyond(c, ehi);
      if (blo == bhi) continue;
      st[i][c] = {blo ? spec.hi : spec.lo, blo ? spec.lo : spec.hi, false};
    }
    // The direction from the first search whose ends bracket p: the estimate's when it crosses,
    // else an interval end's (the estimate may stay above p over the whole range while the
    // lower end crosses; P(unbounded) is taken monotone in the parameter, as the bisection is).
    rows[i].rising = !beyond(0, elo);
    for (int c = 0; c < 3; ++c)
      if (beyond(c, elo) != beyond(c, ehi)) {
        rows[i].rising = !beyond(c, elo);
        break;
      }
    if (st[i][0].done)
      rows[i].note = std::string("P(unbounded) ") + (beyond(0, elo) ? "> " : "<= ") + format_number(p) + " over " + range +
                     ": no crossing";
    else
      rows[i].note = (beyond(0, elo) ? elo : ehi).reason;
  }
  auto middle = [&](double a, double b) { return spec.log ? std::sqrt(a * b) : (a + b) / 2; };
  for (int round = 0; round < spec.max_bisections; ++round) {
    std::vector<std::pair<Key, Search*>> steps;
    for (std::size_t i = 0; i < n; ++i)
      for (auto& s : st[i]) {
        if (s.done) continue;
        const double m = middle(s.a, s.b);  // a middle equal to an end: double precision's last bracket
        if (std::abs(s.b - s.a) <= spec.rtol * std::max(std::abs(s.a), std::abs(s.b)) || m == s.a || m == s.b) {
          s.done = true;
          continue;
        }
        steps.push_back({{i, middle(s.a, s.b)}, &s});
      }
    if (steps.empty()) break;
    std::vector<Key> wanted;
    for (const auto& [k, s] : steps) wanted.push_back(k);
    evaluate(wanted);
    for (const auto& [k, s] : steps) {
      const int c = static_cast<int>(s - st[k.first].data());
      const Eval& e = memo.at(k);
      (beyond(c, e) ? s->b : s->a) = k.second;
      if (c == 0 && beyond(0, e)) rows[k.first].note = e.reason;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    auto crossing = [&](const Search& s) { return std::isnan(s.a) ? NAN : middle(s.a, s.b); };
    if (!std::isnan(st[i][0].a)) {
      rows[i].bounded = st[i][0].a;
      rows[i].unbounded = st[i][0].b;
      rows[i].critical = crossing(st[i][0]);
    }
    const double x1 = crossing(st[i][1]), x2 = crossing(st[i][2]);
    // The upper end crosses p on the stable side of the lower end's crossing.
    rows[i].critical_lo = rows[i].rising ? x1 : x2;
    rows[i].critical_hi = rows[i].rising ? x2 : x1;
  }
  return rows;
}

}  // namespace

std::vector<BoundRow> find_bounds(const BoundSpec& spec, const PoolOptions& pool) {
  if (spec.probability) return find_probability_bounds(spec, pool);
  const std::size_t n = spec.sweep.grid.size();
  struct State {
    double a = NAN, b = NAN;  // bracket: a the bounded side, b the unbounded side
    bool bracketed = false;   // the end points differ
    bool done = false;
  };
  std::vector<BoundRow> rows(n);
  std::vector<State> st(n);
  // One job: outer point p with param = v.
  struct Job {
    std::size_t point;
    double value;
  };
  std::vector<Job> jobs;
  auto run_jobs = [&]() {
    std::vector<std::size_t> idx(jobs.size());
    for (std::size_t k = 0; k < jobs.size(); ++k) idx[k] = k;
    const auto outcomes = run_pool(
        idx,
        [&](std::size_t k) {
          // Run point p with the searched value; its seed depends on p only,
          // so every step of one point's search sees the same noise.
          SweepSpec one = spec.sweep;
          for (const auto& p : spec.params) one.sets.push_back(p + "=" + format_number(jobs[k].value));
          return run_point(one, jobs[k].point);
        },
        pool);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      ++rows[jobs[k].point].runs;
      const RunStatus st = outcomes[k].status;
      if (st == RunStatus::failed || st == RunStatus::timed_out) ++rows[jobs[k].point].failed;
    }
    return outcomes;
  };
  for (std::size_t p = 0; p < n; ++p) {
    rows[p].index = p;
    rows[p].values = spec.sweep.grid.values(p);
  }
  // End points.
  for (std::size_t p = 0; p < n; ++p) {
    jobs.push_back({p, spec.lo});
    jobs.push_back({p, spec.hi});
  }
  auto out = run_jobs();
  // The onset thresholds of each point: u_max and hf_max, and the ratios times its run at lo's.
  std::vector<OnsetBounds> onset(n, OnsetBounds{spec.u_max.value_or(HUGE_VAL), spec.hf_max.value_or(HUGE_VAL)});
  auto relative = [&](double& bound, const std::optional<double>& ratio, const JVec& ref_values, const RunOutcome& lo_run) {
    if (!ratio) return;
    const double ref = largest(ref_values, lo_run.metrics.dof);
    bound = lo_run.status == RunStatus::completed && ref > 0 ? std::min(bound, *ratio * ref) : NAN;
  };
  for (std::size_t p = 0; p < n; ++p) {
    relative(onset[p].u, spec.u_ratio, out[2 * p].metrics.max_abs_u, out[2 * p]);
    relative(onset[p].hf, spec.hf_ratio, out[2 * p].metrics.hf_u, out[2 * p]);
  }
  auto bounded_at = [&](const RunOutcome& o, std::size_t p) { return unbounded_reason(o, spec, onset[p]).empty(); };
  for (std::size_t p = 0; p < n; ++p) {
    if (std::isnan(onset[p].u) || std::isnan(onset[p].hf)) {
      st[p].done = true;
      rows[p].note = std::string(std::isnan(onset[p].u) ? "--u-ratio" : "--hf-ratio") +
                     ": the run at lo did not complete (or had no input), so it gives no reference";
      continue;
    }
    const bool blo = bounded_at(out[2 * p], p), bhi = bounded_at(out[2 * p + 1], p);
    const std::string range = "[" + format_number(spec.lo) + ", " + format_number(spec.hi) + "]";
    if (blo == bhi) {
      st[p].done = true;
      rows[p].note = (blo ? "bounded over " : "unbounded over ") + range + ": no transition";
      continue;
    }
    rows[p].rising = blo;
    st[p].a = blo ? spec.lo : spec.hi;
    st[p].b = blo ? spec.hi : spec.lo;
    st[p].bracketed = true;
    rows[p].note = unbounded_reason(blo ? out[2 * p + 1] : out[2 * p], spec, onset[p]);
  }
  // Bisection, all points in step.
  for (int round = 0; round < spec.max_bisections; ++round) {
    jobs.clear();
    for (std::size_t p = 0; p < n; ++p) {
      if (st[p].done) continue;
      const double a = st[p].a, b = st[p].b, m = spec.log ? std::sqrt(a * b) : (a + b) / 2;
      if (std::abs(b - a) <= spec.rtol * std::max(std::abs(a), std::abs(b)) || m == a || m == b) {
        st[p].done = true;
        continue;
      }
      jobs.push_back({p, m});
    }
    if (jobs.empty()) break;
    out = run_jobs();
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      auto& s = st[jobs[k].point];
      if (bounded_at(out[k], jobs[k].point)) {
        s.a = jobs[k].value;
      } else {
        s.b = jobs[k].value;
        rows[jobs[k].point].note = unbounded_reason(out[k], spec, onset[jobs[k].point]);
      }
    }
  }
  for (std::size_t p = 0; p < n; ++p) {
    if (!st[p].bracketed) continue;
    rows[p].bounded = st[p].a;
    rows[p].unbounded = st[p].b;
    rows[p].critical = spec.log ? std::sqrt(st[p].a * st[p].b) : (st[p].a + st[p].b) / 2;
  }
  return rows;
}

}  // namespace racsim::sweep
