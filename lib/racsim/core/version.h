#pragma once

namespace racsim {
/// Tool version: "<project version>+<git describe>" fixed at configure time.
const char* version();
}  // namespace racsim
