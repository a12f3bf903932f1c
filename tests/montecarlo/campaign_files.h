#pragma once
/// @file
/// Small campaigns for the tests: a short Case 2 base scenario and a campaign file beside it,
/// in a fresh temporary folder.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/common/files.h"

namespace tricert::testing {

/// A fresh folder under the temp dir, named for the test and this process.
inline std::filesystem::path FreshDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("tricert_mc_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// The text with each `from` replaced by its `to` (once each).
inline std::string Replaced(std::string text, const std::vector<std::pair<std::string, std::string>>& edits) {
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

/// DIR/base.toml: paper_case2 flown for `duration_s` (>= 1 s; its statistics windows from 0.5 s).
inline std::filesystem::path WriteShortCase2(const std::filesystem::path& dir, const std::string& duration_s) {
  const auto p = dir / "base.toml";
  WriteText(p, Replaced(ScenarioText(kCase2), {{"duration_s = 12.0", "duration_s = " + duration_s},
                                           {"steady_state_after_s = 4.0", "steady_state_after_s = 0.5"},
                                           {"observer_after_s = 2.0", "observer_after_s = 0.5"}}));
  return p;
}

/// The campaign text: `head` (runs, seed, options) on base.toml, then `dispersions`.
inline std::string CampaignText(const std::string& head, const std::string& dispersions) {
  return "base = \"base.toml\"\n" + head + "\n" + dispersions;
}

/// Two noise dispersions and the initial altitude (the shipped campaign's kinds).
inline const std::string kNoiseDispersions = R"(
[[dispersion]]
field = "noise.position_std_m"
dist = "uniform"
lo = 0.005
hi = 0.015

[[dispersion]]
field = "disturbance.altitude[0].cos"
dist = "normal"
std_relative = 0.2

[[dispersion]]
field = "initial.h_m"
dist = "truncated_normal"
mean = 10.0
std = 0.1
lo = 9.8
hi = 10.2
)";

}  // namespace tricert::testing
