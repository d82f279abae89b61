// A sweep point's CPU against its simulation's in this process (issue 22, target 4):
//
//   build/racsim_sweep_point build/racsim [repeats]
//
// For each case, the same N scenarios (a grid of N values of one key) are
//   (a) loaded here (untimed) and simulated one after the other in this process: the CPU time
//       of sweep::run_scenario (sim::simulate, metrics only), and
//   (b) swept by `racsim sweep ... -j 1 -q`: that process's CPU time, its worker's included
//       (wait4's rusage: parse, checks, resolve, validation, the worker's loads and runs, the
//       pipe, the journal and the summary files),
// in alternating order, `repeats` times (default 3); it prints each ratio (b)/(a) and their
// median. CPU time, not wall time: the machine is shared.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "racsim/core/cpu_time.h"
#include "racsim/sweep/grid.h"
#include "racsim/sweep/sweep.h"

namespace {

using racsim::sweep::SweepSpec;

struct Case {
  const char* name;
  const char* scenario;           // below the source tree
  std::vector<std::string> sets;  // fixed --set
  std::string axis;               // the one --grid
};

std::string read_file(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// CPU seconds of the N in-process simulations.
double in_process(const SweepSpec& spec) {
  std::vector<racsim::sim::Scenario> all;
  for (std::size_t i = 0; i < racsim::sweep::run_count(spec); ++i) all.push_back(racsim::sweep::scenario_of(spec, i));
  const double t0 = racsim::process_cpu_seconds();
  double sink = 0;
  for (const auto& s : all) sink += racsim::sweep::run_scenario(s).metrics.max_abs_e[0];
  const double t = racsim::process_cpu_seconds() - t0;
  if (sink == -1) std::puts("");  // keeps the runs
  return t;
}

/// CPU seconds (user + system) of `racsim sweep` over the same points, its worker's included.
double swept(const std::string& racsim, const Case& c, const std::string& out) {
  std::vector<std::string> args{racsim, "sweep", std::string(RACSIM_SOURCE_DIR) + "/" + c.scenario};
  for (const auto& s : c.sets) args.push_back("--set"), args.push_back(s);
  for (const std::string& a : {std::string("--grid"), c.axis, std::string("-j"), std::string("1"), std::string("-q"),
                               std::string("-o"), out})
    args.push_back(a);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "racsim sweep failed (status %d)\n", status);
    std::exit(1);
  }
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return sec(ru.ru_utime) + sec(ru.ru_stime);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s RACSIM [repeats]\n", argv[0]);
    return 2;
  }
  const std::string racsim = argv[1];
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const std::vector<Case> cases{
      {"two-link ch. 4, 10 s (robust, dual timing, noise)", "scenarios/thesis/ch4_present_P50.yaml",
       {"duration=10", "expect={}"}, "controller.adaptation.P=lin(10,50,200)"},
      {"PUMA 560 from its URDF, 10 s (Slotine-Li, base regressor)", "scenarios/serial/puma560_urdf_slotine_li.yaml",
       {}, "controller.lambda=lin(15,25,12)"},
      {"PUMA 560 from its URDF, 1 s", "scenarios/serial/puma560_urdf_slotine_li.yaml", {"duration=1"},
       "controller.lambda=lin(15,25,60)"},
  };
  const std::string dir = (std::filesystem::temp_directory_path() / ("racsim_sweep_point_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  for (const auto& c : cases) {
    SweepSpec spec;
    spec.source = std::string(RACSIM_SOURCE_DIR) + "/" + c.scenario;
    spec.scenario_text = read_file(spec.source);
    spec.sets = c.sets;
    spec.grid = racsim::sweep::Grid({racsim::sweep::parse_axis(c.axis, false)});
    const auto n = static_cast<double>(racsim::sweep::run_count(spec));
    std::vector<double> ratios;
    std::printf("%s: %g points\n", c.name, n);
    for (int r = 0; r < repeats; ++r) {
      double a, b;
      if (r % 2 == 0) a = in_process(spec), b = swept(racsim, c, dir + "/s.h5");
      else b = swept(racsim, c, dir + "/s.h5"), a = in_process(spec);
      ratios.push_back(b / a);
      std::printf("  in-process %.3f ms/run, sweep point %.3f ms/run: ratio %.3f\n", 1e3 * a / n, 1e3 * b / n, b / a);
    }
    std::sort(ratios.begin(), ratios.end());
    std::printf("  median ratio sweep point / in-process simulation: %.3f\n", ratios[ratios.size() / 2]);
  }
  std::filesystem::remove_all(dir);
  return 0;
}
