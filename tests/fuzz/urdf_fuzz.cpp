// libFuzzer target for the URDF reader (docs/reliability.md): any bytes, written as the URDF file
// of a serial-arm scenario, either load (every check of the loader on the arm: its derived
// quantities, M and g at q = 0, the plant's checks) or are an InputError. Anything else (another exception, a crash, a sanitizer report, a leak, a hang)
// is a finding. Built by scripts/fuzz.sh with clang.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "racsim/core/error.h"
#include "racsim/io/scenario_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/racsim_urdf_fuzz_" + std::to_string(::getpid()) + ".urdf";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  // The scenario `racsim check` reads: the arm from the file, every check of the loader on it.
  const std::string yaml = "plant: {type: serial, urdf: " + path + "}\ncontroller: {scheme: slotine_li}\n";
  try {
    racsim::io::LoadOptions opts;
    opts.limits = racsim::sim::RunLimits{};
    (void)racsim::io::load_scenario_text(yaml, "fuzz.yaml", opts);
  } catch (const racsim::InputError&) {
  }
  return 0;
}
