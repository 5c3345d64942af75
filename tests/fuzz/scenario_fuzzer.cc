// libFuzzer target for the scenario parser (issue 6): runner::load_scenario_text on arbitrary
// bytes. Every input must either load or be rejected with a one-line message naming the file;
// anything else (a crash, an ASan/UBSan report, a leak, an uncaught exception) is a finding.
// Built and run by scripts/fuzz.sh; seeds: scenarios/*.xml and tests/bad_inputs/scenarios/*.xml.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "runner/scenario.h"

#ifndef DUALHEX_SOURCE_DIR
#error "build with -DDUALHEX_SOURCE_DIR=\"/path/to/repo\" (scripts/fuzz.sh does)"
#endif

// The input stands for a file in scenarios/, so the default model (../models/scene.xml) and
// the shipped scenarios' relative model paths resolve and the parser goes past <model>.
static const std::string kName = std::string(DUALHEX_SOURCE_DIR) + "/scenarios/fuzz_input.xml";

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dualhex::runner::Scenario s;
  std::string error;
  const bool ok = dualhex::runner::load_scenario_text(text, kName, &s, &error);
  if (ok) {
    // A scenario that loads has an error-free result and sane basic fields.
    if (!error.empty() || s.name.empty() || !(s.timestep_s > 0.0) || !(s.duration_s > 0.0)) {
      std::fprintf(stderr, "accepted an inconsistent scenario: name '%s' error '%s'\n", s.name.c_str(),
                   error.c_str());
      std::abort();
    }
  } else {
    // Rejected: the message names the file and is a single line.
    if (error.compare(0, kName.size(), kName) != 0 || error.find('\n') != std::string::npos) {
      std::fprintf(stderr, "bad error message: '%s'\n", error.c_str());
      std::abort();
    }
  }
  return 0;
}
