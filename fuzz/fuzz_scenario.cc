// libFuzzer target: the scenario reader (sim::LoadScenarioFromString) on arbitrary bytes.
// Every input must be accepted or refused with a ConfigError (a located, named error); any
// other exception, a crash, a hang, a leak or undefined behaviour is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "common/errors.h"
#include "sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tricert::sim::Scenario s = tricert::sim::LoadScenarioFromString(text, "fuzz.toml");
    (void)s;
  } catch (const tricert::ConfigError&) {
    // a clear refusal: what bad input must get
  }
  return 0;
}
