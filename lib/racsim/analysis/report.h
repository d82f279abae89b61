#pragma once
// What racsim analyze prints (lines for people; its --json is app/json.cpp's) and writes
// (an HDF5 file in the project's netCDF layout, docs/output.md).

#include <string>
#include <vector>

#include "racsim/analysis/analyze.h"

namespace racsim::analysis {

/// The terminal report: the verdict, the exponents, the frozen-time extremes, Floquet.
std::vector<std::string> report_lines(const Analysis& a);

/// Where the analysis file came from (the resolved scenario is the analysis's own).
struct AnalysisSource {
  std::string source;                   ///< the scenario's file, or "<default>"
  std::vector<std::string> overrides;   ///< "--set k=v", ...
};
/// Writes the analysis to `path` atomically (io/output_file.h).
void write_analysis_h5(const std::string& path, const Analysis& a, const AnalysisSource& src);

}  // namespace racsim::analysis
