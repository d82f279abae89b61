#include "racsim/sim/ensemble.h"

#include <algorithm>
#include <cmath>

#include "racsim/core/strings.h"

namespace racsim::sim {

Interval wilson_interval(std::size_t k, std::size_t n, double z) {
  if (n == 0) return {0, 1};
  const double nn = static_cast<double>(n), kk = static_cast<double>(std::min(k, n)), z2 = z * z;
  const double centre = kk + z2 / 2, half = z * std::sqrt(kk * (nn - kk) / nn + z2 / 4), den = nn + z2;
  // At k = 0 and k = n the ends are exactly 0 and 1 (the formula gives them up to round-off).
  return {kk == 0 ? 0.0 : (centre - half) / den, kk == nn ? 1.0 : (centre + half) / den};
}

double quantile_sorted(const std::vector<double>& x, double p) {
  if (x.empty()) return NAN;
  const double h = static_cast<double>(x.size() - 1) * p;
  const auto j = static_cast<std::size_t>(std::floor(h));
  if (j + 1 >= x.size()) return x.back();
  const double f = h - static_cast<double>(j);
  if (f == 0 || x[j] == x[j + 1]) return x[j];  // also +inf beside +inf (inf − inf would be NaN)
  return x[j] + f * (x[j + 1] - x[j]);
}

EnsembleStats ensemble_stats(const std::vector<Member>& members, MetricShape shape) {
  EnsembleStats s;
  s.joints = shape.joints;
  std::vector<const Metrics*> done;
  std::vector<double> td;
  for (const auto& m : members) {
    if (m.kind == Member::failed) {
      ++s.failed;
      continue;
    }
    if (m.kind == Member::completed) {
      ++s.completed;
      done.push_back(&m.metrics);
      td.push_back(HUGE_VAL);
    } else {
      ++s.diverged;
      td.push_back(m.diverged_time);
    }
  }
  if (s.members() > 0) s.p_diverged = static_cast<double>(s.diverged) / static_cast<double>(s.members());
  s.p_interval = wilson_interval(s.diverged, s.members());
  std::sort(td.begin(), td.end());
  for (std::size_t q = 0; q < kQuantileLevels.size(); ++q) {
    s.diverged_time[q] = quantile_sorted(td, kQuantileLevels[q]);
    s.quantile[q] = Metrics(shape);
  }
  // Metric by metric, entry by entry: the sorted values over the completed members.
  std::size_t metric = 0;
  for_each_metric(s.quantile[0], [&](const char*, int width, bool, const char*, const double*) {
    for (int j = 0; j < width; ++j) {
      std::vector<double> v;
      for (const Metrics* m : done) {
        std::size_t c = 0;
        for_each_metric(*m, [&](const char*, int, bool, const char*, const double* x) {
          if (c++ == metric && !std::isnan(x[j])) v.push_back(x[j]);  // NaN: no value (a contact metric never in contact)
        });
      }
      std::sort(v.begin(), v.end());
      for (std::size_t q = 0; q < kQuantileLevels.size(); ++q) {
        std::size_t c = 0;
        for_each_metric(s.quantile[q], [&](const char*, int, bool, const char*, double* x) {
          if (c++ == metric) x[j] = quantile_sorted(v, kQuantileLevels[q]);
        });
      }
    }
    ++metric;
  });
  return s;
}

namespace {

/// The values of metric `name` in m (width entries), or nullptr.
const double* metric_values(const Metrics& m, const std::string& name, int* width) {
  const double* out = nullptr;
  for_each_metric(m, [&](const char* n, int w, bool, const char*, const double* v) {
    if (name == n) out = v, *width = w;
  });
  return out;
}

void check_bound(const std::string& key, const Bound& b, const double* v, int n, std::vector<std::string>& fails) {
  auto one = [&](const std::optional<Diag>& lim, bool below) {
    if (!lim) return;
    for (int i = 0; i < n; ++i) {
      const double l = lim->values.size() == 1 ? lim->values[0] : lim->values.at(i);
      if (below ? v[i] < l : v[i] > l) continue;  // NaN (no member) fails both
      fails.push_back(key + (below ? ".below" : ".above") + ":" + (n > 1 ? " joint " + std::to_string(i + 1) : "") +
                      " measured " + (std::isnan(v[i]) ? std::string("NaN (no completed member)") : format_number(v[i])) +
                      ", expected " + (below ? "below " : "above ") + format_number(l));
    }
  };
  one(b.below, true);
  one(b.above, false);
}

}  // namespace

std::vector<std::string> check_ensemble(const EnsembleExpect& x, const EnsembleStats& s) {
  std::vector<std::string> fails;
  const std::string n = std::to_string(s.members());
  if (x.seeds && s.members() < *x.seeds)
    fails.push_back("expect.ensemble.seeds: the statements are made over at least " + std::to_string(*x.seeds) +
                    " members, this ensemble has " + n + " (racsim run --seeds " + std::to_string(*x.seeds) + ")");
  if (x.p_diverged) {
    const std::string measured = " measured " + std::to_string(s.diverged) + " of " + n + " diverged, P(diverged) in [" +
                                 format_short(s.p_interval.lo, 4) + ", " + format_short(s.p_interval.hi, 4) +
                                 "] (Wilson 95 %)";
    if (const auto& b = x.p_diverged->below; b && !(s.members() > 0 && s.p_interval.hi < b->values[0]))
      fails.push_back("expect.ensemble.p_diverged.below:" + measured + ", expected the interval below " +
                      format_number(b->values[0]));
    if (const auto& b = x.p_diverged->above; b && !(s.members() > 0 && s.p_interval.lo > b->values[0]))
      fails.push_back("expect.ensemble.p_diverged.above:" + measured + ", expected the interval above " +
                      format_number(b->values[0]));
  }
  for (const auto& m : x.entries()) {
    if (!*m.bounds) continue;
    const std::string metric = m.name;
    for (const auto& [level, b] : (*m.bounds)->given()) {
      std::size_t q = 0;
      while (std::string(kQuantileNames[q]) != level) ++q;
      const std::string key = "expect.ensemble." + metric + "." + level;
      if (metric == "diverged_time") {
        check_bound(key, *b, &s.diverged_time[q], 1, fails);
        continue;
      }
      int width = 0;
      const double* v = metric_values(s.quantile[q], metric, &width);
      check_bound(key, *b, v, width, fails);
    }
  }
  return fails;
}

}  // namespace racsim::sim
