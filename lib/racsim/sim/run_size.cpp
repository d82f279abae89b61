#include "racsim/sim/run_size.h"

#include <cmath>

#include "racsim/core/strings.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {

namespace {

class ChannelProbe final : public LogSink {
 public:
  int columns = 0;
  void begin(const ChannelList& channels) override {
    for (const auto& c : channels) columns += c.width;
  }
  bool channels_only() const override { return true; }
  void row() override {}
  void end(const RunResult&) override {}
};

}  // namespace

double run_steps(const Scenario& s) { return std::round(s.duration / s.integrator.step); }

RunSize estimate_run_size(const Scenario& s) {
  RunSize z;
  z.steps = run_steps(s);
  const double every = std::max(1.0, std::round(*s.logging.period / s.integrator.step));
  z.rows = std::floor(z.steps / every) + 1 + (std::fmod(z.steps, every) != 0 ? 1 : 0);
  ChannelProbe probe;
  simulate(s, &probe);  // returns after begin(): no exception, whose first throw in a static executable sorts every unwind entry (~4 ms)
  z.columns = probe.columns;
  return z;
}

std::string run_size_text(const RunSize& z) {
  auto count = [](double x) { return x < 1e15 ? std::to_string(static_cast<long long>(x)) : format_short(x, 3); };
  return count(z.steps) + " steps; logs " + count(z.rows) + " rows x " + std::to_string(z.columns) +
         " columns = " + byte_size_text(z.bytes()) + " (uncompressed)";
}

}  // namespace racsim::sim
