#pragma once
// A logged signal: where it goes in the output file, its unit, and where to
// read its current value. Channels are built once before the run; the logger
// copies `width` doubles from `data` at each log instant (no allocation).

#include <string>
#include <vector>

namespace racsim {

struct Channel {
  std::string path;         ///< HDF5 dataset path, e.g. "plant/q"
  std::string unit;         ///< e.g. "rad": a unit string (UDUNITS/pint syntax), "1" for a pure number;
                            ///< empty when the columns' units differ (each label then ends in "[unit]")
  std::string description;  ///< one line of meaning
  int width = 1;            ///< columns per row
  const double* data = nullptr;
  std::vector<std::string> columns;  ///< optional column labels, "name [unit]" or "name"
};

using ChannelList = std::vector<Channel>;

}  // namespace racsim
