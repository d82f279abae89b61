// racsim's two-link default run against its hand-written floor (bench/floor_two_link.cpp), in one
// process (issue 22, target 3: ≤ 1.10×). First it checks that the floor's metrics are racsim's,
// every bit (a difference is printed and the program exits 1 before it times anything). Then it
// times REPS pairs, in alternating order, on the thread's CPU clock and prints the medians and
// the ratio racsim / floor. docs/performance.md:
//
//   build/racsim_bench_floor [REPS]          (default 21)
//   scripts/bench_floor.sh                   (this and the instruction counts of callgrind)
//
// `build/racsim_bench_floor --once` checks and runs each once (for callgrind: its inclusive
// counts of racsim::sim::simulate and floor2::run are the two runs' instructions).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "racsim/core/cpu_time.h"
#include "floor_two_link.h"
#include "racsim/io/embedded.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/simulation.h"

namespace {

using racsim::sim::RunResult;

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Every metric of racsim's run against the floor's; prints the ones that differ.
int compare(const RunResult& r, const floor2::Result& f) {
  int differ = 0;
  auto one = [&](const char* name, double a, double b) {
    if (bits(a) == bits(b)) return;
    ++differ;
    std::printf("  %-22s racsim %.17g  floor %.17g  (relative %.2e)\n", name, a, b,
                std::abs(a - b) / std::max(std::abs(a), std::abs(b)));
  };
  const auto& m = r.metrics;
  for (int i = 0; i < 2; ++i) {
    const std::string j = "[" + std::to_string(i + 1) + "]";
    one(("max_abs_e" + j).c_str(), m.max_abs_e(i), f.max_abs_e[i]);
    one(("rms_e" + j).c_str(), m.rms_e(i), f.rms_e[i]);
    one(("max_abs_u" + j).c_str(), m.max_abs_u(i), f.max_abs_u[i]);
    one(("rms_u" + j).c_str(), m.rms_u(i), f.rms_u[i]);
    one(("int_e2" + j).c_str(), m.int_e2(i), f.int_e2[i]);
    one(("int_u2" + j).c_str(), m.int_u2(i), f.int_u2[i]);
    one(("hf_u" + j).c_str(), m.hf_u(i), f.hf_u[i]);
  }
  one("peak_xbar_norm", m.peak_xbar_norm, f.peak_xbar_norm);
  one("max_integrator_error", m.max_integrator_error, f.max_integrator_error);
  one("drift", m.drift, f.drift);
  one("saturated", m.saturated, f.saturated);
  if (r.steps != f.steps || r.samples != f.samples || (r.status != racsim::sim::Status::completed) != f.diverged) {
    ++differ;
    std::printf("  counts: racsim %ld steps, %ld samples; floor %ld steps, %ld samples\n", r.steps, r.samples,
                f.steps, f.samples);
  }
  return differ;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const bool once = argc > 1 && std::string(argv[1]) == "--once";
  const int reps = !once && argc > 1 ? std::atoi(argv[1]) : 21;
  if (reps < 1) {
    std::fprintf(stderr, "usage: racsim_bench_floor [REPS | --once]\n");
    return 2;
  }
  const racsim::sim::Scenario s =
      racsim::io::load_scenario_text(racsim::io::embedded_default_scenario(), "<embedded default>");

  const RunResult r = racsim::sim::simulate(s, nullptr);
  const floor2::Result f = floor2::run();
  const int differ = compare(r, f);
  if (differ) {
    std::printf("the floor's metrics differ from racsim's in %d values: no timing\n", differ);
    return 1;
  }
  std::printf("metrics: the floor's equal racsim's, every bit (%d metrics, %ld steps, %ld samples)\n",
              7 * 2 + 4, f.steps, f.samples);
  if (once) return 0;

  std::vector<double> t_racsim, t_floor, ratio;
  double sink = 0;
  for (int i = 0; i < reps; ++i) {
    double a = 0, b = 0;
    for (int k = 0; k < 2; ++k) {
      if ((i + k) % 2 == 0) {
        const double t0 = racsim::thread_cpu_seconds();
        const RunResult rr = racsim::sim::simulate(s, nullptr);
        a = racsim::thread_cpu_seconds() - t0;
        sink += rr.metrics.max_abs_e(0);
      } else {
        const double t0 = racsim::thread_cpu_seconds();
        const floor2::Result ff = floor2::run();
        b = racsim::thread_cpu_seconds() - t0;
        sink += ff.max_abs_e[0];
      }
    }
    t_racsim.push_back(a);
    t_floor.push_back(b);
    ratio.push_back(a / b);
  }
  const double mr = median(t_racsim), mf = median(t_floor);
  std::printf("racsim %.3f ms, floor %.3f ms (medians of %d pairs, thread CPU time)\n", 1e3 * mr, 1e3 * mf, reps);
  std::printf("ratio racsim / floor: %.3f (median of the pairs' ratios; of the medians %.3f; lowest %.3f)\n",
              median(ratio), mr / mf, *std::min_element(ratio.begin(), ratio.end()));
  return sink == 12345.0 ? 3 : 0;
}
