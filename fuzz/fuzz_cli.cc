// libFuzzer target: the command line's parsing and checking (tricert::cli::Parse), nothing
// run. The input is split at newlines into arguments. Every input must parse or be refused
// with a UsageExit (CLI11's usage errors, --help) or a ConfigError (a bad value).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/errors.h"
#include "tools/tricert/cli.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args(1);
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      args.emplace_back();
    } else {
      args.back().push_back(c);
    }
  }
  if (args.size() > 64) return 0;  // a command line, not a file
  try {
    const tricert::cli::Invocation v = tricert::cli::Parse(args);
    (void)v;
  } catch (const tricert::cli::UsageExit&) {
  } catch (const tricert::ConfigError&) {
  }
  return 0;
}
