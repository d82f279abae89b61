#include "racsim/sweep/bound.h"

#include "racsim/core/strings.h"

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
  return unbounded_reason(o, spec.drift_max, spec.saturated_max);
}

namespace {
bool is_bounded(const RunOutcome& o, const BoundSpec& spec) { return unbounded_reason(o, spec).empty(); }
}  // namespace

std::vector<BoundRow> find_bounds(const BoundSpec& spec, const PoolOptions& pool) {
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
  for (std::size_t p = 0; p < n; ++p) {
    const bool blo = is_bounded(out[2 * p], spec), bhi = is_bounded(out[2 * p + 1], spec);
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
    rows[p].note = unbounded_reason(blo ? out[2 * p + 1] : out[2 * p], spec);
  }
  // Bisection, all points in step.
  for (;;) {
    jobs.clear();
    for (std::size_t p = 0; p < n; ++p) {
      if (st[p].done) continue;
      const double a = st[p].a, b = st[p].b;
      if (std::abs(b - a) <= spec.rtol * std::max(std::abs(a), std::abs(b))) {
        st[p].done = true;
        continue;
      }
      jobs.push_back({p, spec.log ? std::sqrt(a * b) : (a + b) / 2});
    }
    if (jobs.empty()) break;
    out = run_jobs();
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      auto& s = st[jobs[k].point];
      if (is_bounded(out[k], spec)) {
        s.a = jobs[k].value;
      } else {
        s.b = jobs[k].value;
        rows[jobs[k].point].note = unbounded_reason(out[k], spec);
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
