// racsim benchmarks (Google Benchmark). Figures go to docs/performance.md:
//   build/racsim_bench --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>

#include "racsim/core/cpu_time.h"
#include "racsim/core/version.h"
#include "racsim/io/hdf5_writer.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/model/rigid_arm.h"
#include "racsim/model/serial_arm.h"
#include "racsim/model/serial_regressors.h"
#include "racsim/sim/integrator.h"
#include "racsim/sim/simulation.h"
#include "racsim/sim/task_reference.h"

namespace {

using namespace racsim;

sim::Scenario thesis(const char* file) {
  return io::load_scenario_file(std::string(RACSIM_SOURCE_DIR "/scenarios/thesis/") + file);
}

void BM_PlantDerivatives(benchmark::State& st) {
  const model::RigidArm arm(model::PlantConfig{}, model::DisturbanceConfig{});
  model::RigidArm::State x;
  x << 0.3, 1.1, 0.5, -0.4;
  const Vec2 u(100, 40);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(arm.derivatives(0.1, x, u));
  }
}
BENCHMARK(BM_PlantDerivatives);

void BM_PlantStep(benchmark::State& st) {
  const auto method = static_cast<sim::Method>(st.range(0));
  const model::RigidArm arm(model::PlantConfig{}, model::DisturbanceConfig{});
  sim::Stepper<model::RigidArm::State> stepper(method);
  model::RigidArm::State x;
  x << 0.3, 1.1, 0.5, -0.4;
  const Vec2 u(100, 40);
  auto f = [&](double t, const model::RigidArm::State& s) { return arm.derivatives(t, s, u); };
  double t = 0;
  for (auto _ : st) {
    stepper.invalidate();  // worst case: no FSAL reuse
    benchmark::DoNotOptimize(stepper.step(f, t, x, 0.0005));
    t += 0.0005;
    if (t > 1) {
      t = 0;
      x << 0.3, 1.1, 0.5, -0.4;
    }
  }
  st.SetLabel(sim::method_name(method));
}
BENCHMARK(BM_PlantStep)->Arg(static_cast<int>(sim::Method::rk45))->Arg(static_cast<int>(sim::Method::rk4));

// The 6-DOF PUMA 560 of SPEC 9 (drives on), at a moving state.
const sim::Scenario& puma() {
  static const sim::Scenario s = io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/serial/puma560_slotine_li.yaml");
  return s;
}

void BM_SerialForwardDynamics(benchmark::State& st) {
  const model::SerialArm arm(puma().plant.arm);
  model::SerialArm::State x(12);
  x << 0.1, 0.7, 2.9, -0.4, 0.9, 0.2, 1.0, -0.8, 1.2, 2.0, -1.5, 3.0;
  JVec u(6);
  u << 10, 30, 5, 1, 0.5, 0.2;
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(arm.derivatives(0.1, x, u));
  }
}
BENCHMARK(BM_SerialForwardDynamics);

void BM_SerialInverseDynamics(benchmark::State& st) {
  const model::SerialArm arm(puma().plant.arm);
  JVec q(6), qd(6), qdd(6);
  q << 0.1, 0.7, 2.9, -0.4, 0.9, 0.2;
  qd << 1.0, -0.8, 1.2, 2.0, -1.5, 3.0;
  qdd << 3, -2, 1, 5, -4, 2;
  for (auto _ : st) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(arm.inverse_dynamics(q, qd, qdd));
  }
}
BENCHMARK(BM_SerialInverseDynamics);

// The Slotine–Li regressor Y(q, q', v, a): the standard one (84 columns) and the base one (58).
void BM_SerialRegressor(benchmark::State& st) {
  const auto& s = puma();
  const model::SerialRegressors family(s.plant.arm, s.plant.arm->drive_terms());
  const auto W = family.make(st.range(0) == 0 ? "standard" : "base");
  JVec q(6), qd(6), v(6), a(6);
  q << 0.1, 0.7, 2.9, -0.4, 0.9, 0.2;
  qd << 1.0, -0.8, 1.2, 2.0, -1.5, 3.0;
  v << 1.1, -0.7, 1.0, 2.2, -1.4, 2.9;
  a << 3, -2, 1, 5, -4, 2;
  model::RegressorMat Y;
  for (auto _ : st) {
    benchmark::DoNotOptimize(q);
    W->evaluate(q, qd, v, a, Y);
    benchmark::DoNotOptimize(Y.data());
  }
  st.SetLabel(std::string(W->name()) + ", " + std::to_string(W->size()) + " parameters");
}
BENCHMARK(BM_SerialRegressor)->Arg(0)->Arg(1);

// A whole 10-s run, metrics only: cost per simulated second = time / 10.
void BM_Run10s(benchmark::State& st, const char* file) {
  io::LoadOptions ten_seconds;
  ten_seconds.sets = {"duration=10", "expect={}"};
  const std::string path = std::string(file).find('/') == std::string::npos
                               ? std::string(RACSIM_SOURCE_DIR "/scenarios/thesis/") + file
                               : std::string(RACSIM_SOURCE_DIR "/scenarios/") + file;
  const sim::Scenario s = io::load_scenario_file(path, ten_seconds);
  sim::RunResult r;
  for (auto _ : st) benchmark::DoNotOptimize(r = sim::simulate(s, nullptr));
  st.counters["sim_s"] = s.duration;
  st.counters["steps"] = static_cast<double>(r.steps);
  st.counters["substeps"] = static_cast<double>(r.substeps);
}
BENCHMARK_CAPTURE(BM_Run10s, slotine_li_single, "ch3_slotine_single_zero.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, pd, "ch5_pd.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, two_norm_single, "ch3_two_norm_single_zero_unitgain.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, slotine_li_dual, "ch3_slotine_dual_zero_P5.yaml")->Unit(benchmark::kMillisecond);
// The richest rigid scheme: ch. 4 present, dual timing, noise (at its stable searched gains).
BENCHMARK_CAPTURE(BM_Run10s, robust_sigma_dual_noise, "ch4_present_P50.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, robust_deadzone_dual_noise, "ch4_improved_abs.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, decentralized_noise, "ch5_present_noise.yaml")->Unit(benchmark::kMillisecond);
// Chapter 6: the flexible-joint arm (case A, searched gains), rk45_adaptive at its default tolerances
// (rtol 1e-8, atol 1e-10), three tasks (1 / 2 / 10 ms), the 11-parameter regressor.
BENCHMARK_CAPTURE(BM_Run10s, flexible_case_a, "ch6_case_a_tuned.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, flexible_case_b, "ch6_case_b_tuned.yaml")->Unit(benchmark::kMillisecond);
// Serial arms: the 6-DOF PUMA 560 under Slotine–Li (0.5 ms step, 1 ms control, base regressor, 58
// parameters), the ch. 4 robust scheme (joint-wise regressor, 162 parameters, 5 ms feedforward), and
// the thesis's two-link arm as a serial plant against its closed form (slotine_li_single above).
BENCHMARK_CAPTURE(BM_Run10s, puma560_slotine_li, "serial/puma560_slotine_li.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, puma560_robust, "serial/puma560_robust.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, two_link_serial, "serial/two_link_thesis_slotine_li.yaml")->Unit(benchmark::kMillisecond);

// A task-space reference (issue 23, item 2): the PUMA's tool on a line and a circle, six task rows.
BENCHMARK_CAPTURE(BM_Run10s, puma560_task_line_circle, "serial/puma560_task_line_circle.yaml")->Unit(benchmark::kMillisecond);

// The inverse kinematics of one integrator tick of that run (docs/task_space.md): the task
// trajectory's point, the warm-started Newton-DLS solve, q' and q'' (two LU solves and J'q'),
// t stepping by the scenario's 0.5 ms along its whole path (then again from the start).
void BM_TaskReferenceTick(benchmark::State& st) {
  const sim::Scenario s =
      io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/serial/puma560_task_line_circle.yaml");
  JVec q0(6);
  for (int i = 0; i < 6; ++i) q0(i) = s.initial.q->at(static_cast<std::size_t>(i));
  auto ref = sim::make_task_reference(s, q0);
  const double h = s.integrator.step;
  const long n_end = sim::ticks(s.duration, h);
  JVec r(6), rd(6), rdd(6);
  long k = 0, iterations = 0, ticks = 0;
  for (auto _ : st) {
    if (k > n_end) ref->reset(q0), k = 0;
    iterations += ref->at(static_cast<double>(k++) * h, r, rd, rdd).iterations;
    ++ticks;
    benchmark::DoNotOptimize(rdd.data());
  }
  st.counters["newton_per_tick"] = static_cast<double>(iterations) / static_cast<double>(std::max(1L, ticks));
}
BENCHMARK(BM_TaskReferenceTick);

// The 10-s Slotine–Li case with the HDF5 file written (the target: < 30 ms).
void BM_Run10sWithHdf5(benchmark::State& st) {
  const sim::Scenario s = thesis("ch3_slotine_single_zero.yaml");
  const std::string out = "/tmp/racsim_bench_" + std::to_string(::getpid()) + ".h5";
  const io::RunMetadata meta = io::run_metadata(s, "bench");
  for (auto _ : st) {
    io::Hdf5Writer w(out, meta);
    benchmark::DoNotOptimize(sim::simulate(s, &w));
  }
  std::remove(out.c_str());
}
BENCHMARK(BM_Run10sWithHdf5)->Unit(benchmark::kMillisecond);

// The rows of one run, kept to be written again: its channels and every row's values.
class Recording final : public sim::LogSink {
 public:
  void begin(const ChannelList& channels) override {
    channels_ = channels;
    for (const auto& c : channels_) width_ += static_cast<std::size_t>(c.width);
  }
  void row() override {
    for (const auto& c : channels_) values_.insert(values_.end(), c.data, c.data + c.width);
  }
  void end(const sim::RunResult&) override {}
  std::size_t width() const { return width_; }
  std::size_t rows() const { return values_.size() / width_; }
  /// The channels, reading their values from `row` (width() doubles).
  ChannelList replay_channels(const double* row) const {
    ChannelList list = channels_;
    std::size_t k = 0;
    for (auto& c : list) c.data = row + k, k += static_cast<std::size_t>(c.width);
    return list;
  }
  const double* row_values(std::size_t r) const { return values_.data() + (r % rows()) * width_; }

 private:
  ChannelList channels_;
  std::size_t width_ = 0;
  std::vector<double> values_;
};

// The logging path alone: the default scenario's rows (51 columns, 5001 rows per 10 s) written
// again through Hdf5Writer, `range(1)` rows (the recording repeated), compression none (0) or
// deflate (1). Counters: wall and CPU time of the whole process (both threads) per row, µs.
void BM_Hdf5Rows(benchmark::State& st) {
  static const Recording rec = [] {
    Recording r;
    sim::simulate(thesis("ch3_slotine_single_zero.yaml"), &r);
    return r;
  }();
  sim::Scenario s = thesis("ch3_slotine_single_zero.yaml");
  io::RunMetadata meta = io::run_metadata(s, "bench");
  meta.deflate = st.range(0) == 1;
  const std::size_t rows = static_cast<std::size_t>(st.range(1));
  std::vector<double> current(rec.width());
  const ChannelList channels = rec.replay_channels(current.data());
  const std::string out = "/tmp/racsim_bench_rows_" + std::to_string(::getpid()) + ".h5";
  double cpu = 0, wall = 0;
  for (auto _ : st) {
    // A new file each time: renamed over an old one, ext4 (auto_da_alloc) would write the new
    // one's data back at the rename, a cost of overwriting, not of logging.
    st.PauseTiming();
    std::remove(out.c_str());
    st.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = racsim::process_cpu_seconds();
    io::Hdf5Writer w(out, meta);
    w.begin(channels);
    for (std::size_t r = 0; r < rows; ++r) {
      const double* v = rec.row_values(r);
      std::copy(v, v + rec.width(), current.begin());
      w.row();
    }
    w.end(sim::RunResult{});
    cpu += racsim::process_cpu_seconds() - c0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  std::remove(out.c_str());
  const double n = static_cast<double>(st.iterations()) * static_cast<double>(rows);
  st.counters["columns"] = static_cast<double>(rec.width());
  st.counters["cpu_us_per_row"] = 1e6 * cpu / n;
  st.counters["wall_us_per_row"] = 1e6 * wall / n;
}
BENCHMARK(BM_Hdf5Rows)->ArgsProduct({{0, 1}, {5001, 100000}})->ArgNames({"deflate", "rows"})->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);  // the CLI's malloc policy (app/main.cpp)
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
