#pragma once
/// @file
/// File helpers shared by the test suites: the shipped scenarios and whole-file reads.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tricert::testing {

/// The repository root (compiled in by tests/CMakeLists.txt).
inline const std::string kSourceDir = TRICERT_SOURCE_DIR;
inline const std::string kCase1 = kSourceDir + "/scenarios/paper_case1.toml";
inline const std::string kCase2 = kSourceDir + "/scenarios/paper_case2.toml";

/// The whole file as text ("" if it cannot be read; the caller's assertions then fail).
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The file's text with the first `from` replaced by `to`; "" when `from` is not there (the
/// caller's load then fails, naming the file).
inline std::string ReadTextWithLine(const std::filesystem::path& path, const std::string& from,
                                    const std::string& to) {
  std::string text = ReadText(path);
  const auto at = text.find(from);
  if (at == std::string::npos) return "";
  return text.replace(at, from.size(), to);
}

}  // namespace tricert::testing
