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

/// A scenario file's text with the paths of its `gain_files` line made absolute (against the
/// file's folder, as the loader resolves them), so that the text still finds its gain files
/// when it is loaded from a string (whose folder is the working directory) or written
/// elsewhere. Only that line changes: every other line and column stays the file's.
inline std::string ScenarioText(const std::filesystem::path& path) {
  const std::string text = ReadText(path);
  const std::string key = "\ngain_files = [";
  const auto at = text.find(key);
  if (at == std::string::npos) return text;
  const auto end = text.find(']', at);
  if (end == std::string::npos) return text;
  const std::string folder = std::filesystem::absolute(path).parent_path().string() + "/";
  std::string line;
  bool in_string = false;
  for (auto i = at; i < end; ++i) {
    line += text[i];
    if (text[i] != '"') continue;
    in_string = !in_string;
    if (in_string && text[i + 1] != '/') line += folder;
  }
  return text.substr(0, at) + line + text.substr(end);
}

/// The scenario file's text (ScenarioText) with the first `from` replaced by `to`; "" when
/// `from` is not there (the caller's load then fails, naming the file).
inline std::string ReadTextWithLine(const std::filesystem::path& path, const std::string& from,
                                    const std::string& to) {
  std::string text = ScenarioText(path);
  const auto at = text.find(from);
  if (at == std::string::npos) return "";
  return text.replace(at, from.size(), to);
}

}  // namespace tricert::testing
