#pragma once
/// @file
/// Whether to colour a bench's own console reporter as Google Benchmark would colour its
/// own: --benchmark_color=true|yes|1, or auto / unset when stdout is a terminal.

#include <unistd.h>

#include <cstdio>
#include <string>

namespace tricert::bench {

inline bool ConsoleColor(int argc, char** argv) {
  bool color = isatty(fileno(stdout)) != 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--benchmark_color=", 0) == 0) {
      const std::string v = a.substr(18);
      color = v == "true" || v == "yes" || v == "1" || (v == "auto" && color);
    }
  }
  return color;
}

}  // namespace tricert::bench
