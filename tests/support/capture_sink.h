#pragma once
// A LogSink that keeps every row of every channel in memory, for tests.
#include <map>
#include <string>
#include <vector>

#include "racsim/sim/simulation.h"

namespace racsim::testing {

class CaptureSink final : public sim::LogSink {
 public:
  void begin(const ChannelList& channels) override {
    channels_ = channels;
    for (const auto& c : channels_) rows_[c.path].clear();
  }
  void row() override {
    for (const auto& c : channels_) rows_[c.path].emplace_back(c.data, c.data + c.width);
  }
  void end(const sim::RunResult& r) override { result = r; }

  /// Rows of one channel: [row][column].
  const std::vector<std::vector<double>>& operator[](const std::string& path) const { return rows_.at(path); }
  bool has(const std::string& path) const { return rows_.count(path) != 0; }
  std::size_t rows() const { return rows_.at("time").size(); }
  sim::RunResult result;

 private:
  ChannelList channels_;
  std::map<std::string, std::vector<std::vector<double>>> rows_;
};

}  // namespace racsim::testing
