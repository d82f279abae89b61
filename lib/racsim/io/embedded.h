#pragma once

namespace racsim::io {
/// The YAML text of scenarios/thesis/ch3_slotine_single_zero.yaml, embedded at build time.
const char* embedded_default_scenario();
/// Its name, used for the default output file.
const char* embedded_default_name();
}  // namespace racsim::io
