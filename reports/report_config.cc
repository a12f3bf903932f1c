#include "reports/report_config.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/config_reader.h"
#include "common/errors.h"
#include "common/output_folder.h"
#include "common/validate.h"

namespace tricert::reports {

namespace {

struct KindInfo {
  StageKind kind;
  const char* name;
  std::vector<std::string> fields;  ///< the fields a stage of this kind reads, besides id, kind, title
};

const std::vector<KindInfo>& Kinds() {
  static const std::vector<KindInfo> kKinds = {
      {StageKind::kCompare, "compare", {"scenario", "mode", "candidate", "require", "paper_figures"}},
      {StageKind::kFlight, "flight", {"scenario", "gains", "mode", "seed", "require", "paper_figures", "required"}},
      {StageKind::kGains, "gains", {"scenario", "gains", "required"}},
      {StageKind::kProve, "prove", {"scenario", "channel", "gains", "arithmetic", "required"}},
      {StageKind::kMonteCarlo, "montecarlo", {"campaign", "threads", "required"}},
      {StageKind::kNumerics, "numerics", {"scenario", "samples", "required"}},
      {StageKind::kFirmwareCheck, "firmware_check", {"scenario", "required"}},
      {StageKind::kCertify, "certify", {"scenario", "gains", "required"}},
  };
  return kKinds;
}

const KindInfo& Info(StageKind k) {
  for (const auto& i : Kinds()) {
    if (i.kind == k) return i;
  }
  return Kinds().front();
}

std::string ReadFileText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw IoError("cannot read " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// A path field: relative to the report file, and a readable file.
std::filesystem::path InputPath(ConfigReader& r, const std::string& key, const std::filesystem::path& base_dir,
                                const std::string& where) {
  const std::string text = r.String(key);
  if (text.empty()) FailField("", r.Where(key) + where + "." + key, "\"\"", "a file name (relative to the report file)");
  std::filesystem::path p(text);
  if (p.is_relative()) p = base_dir / p;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    FailField("", r.Where(key) + where + "." + key, "\"" + text + "\"",
              "a readable file (relative to the report file: " + p.string() + ")");
  }
  return p;
}

ReportConfig Read(ConfigReader& r, const std::filesystem::path& file, std::string hash) {
  ReportConfig c;
  c.file = file;
  c.hash = std::move(hash);
  c.name = r.String("name");
  try {
    ValidateName(c.name, "name");
  } catch (const ConfigError& e) {
    throw ConfigError(r.Where("name") + e.what());
  }
  c.description = r.String("description", "");
  const std::filesystem::path base_dir = file.parent_path();
  std::vector<std::string> kind_names;
  std::set<std::string> every_field;
  for (const auto& i : Kinds()) {
    kind_names.push_back(i.name);
    every_field.insert(i.fields.begin(), i.fields.end());
  }
  std::vector<ConfigReader> entries = r.TableArray("stage");
  if (entries.empty()) FailField("", r.Where() + "stage", "(none)", "at least one [[stage]]");
  std::set<std::string> ids;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    ConfigReader& e = entries[k];
    const std::string where = "stage[" + std::to_string(k) + "]";
    StageConfig s;
    s.where = e.Where();
    s.id = e.String("id");
    try {
      ValidateName(s.id, where + ".id");
    } catch (const ConfigError& err) {
      throw ConfigError(e.Where("id") + err.what());
    }
    if (!ids.insert(s.id).second) {
      FailField("", e.Where("id") + where + ".id", "\"" + s.id + "\"", "distinct stage ids (each names a folder under --out)");
    }
    const std::string kind = e.String("kind");
    bool known = false;
    for (const auto& i : Kinds()) {
      if (kind == i.name) s.kind = i.kind, known = true;
    }
    if (!known) FailField("", e.Where("kind") + where + ".kind", "\"" + kind + "\"", "one of " + Join(kind_names));
    const KindInfo& info = Info(s.kind);
    // A field of another kind is not silently ignored: it does not apply here.
    for (const std::string& key : e.Keys()) {
      if (key == "id" || key == "kind" || key == "title") continue;
      const bool mine = std::find(info.fields.begin(), info.fields.end(), key) != info.fields.end();
      if (!mine && every_field.count(key) != 0) {
        FailField("", e.Where(key) + where + "." + key, "(given)",
                  std::string("no such field on a '") + info.name + "' stage (its fields: " +
                      (info.fields.empty() ? std::string("none besides id, kind, title") : Join(info.fields)) + ")");
      }
    }
    s.title = e.String("title", "");
    const auto has = [&](const char* f) { return std::find(info.fields.begin(), info.fields.end(), f) != info.fields.end(); };
    if (has("scenario")) s.scenario = InputPath(e, "scenario", base_dir, where);
    if (has("campaign")) s.campaign = InputPath(e, "campaign", base_dir, where);
    if (has("gains")) s.gains = e.String("gains", "");
    if (has("candidate")) s.candidate = e.String("candidate", "");
    if (has("mode") && e.Has("mode")) s.mode = e.Choice("mode", "sampled", {"continuous", "sampled"});
    if (has("seed") && e.Has("seed")) {
      s.seed = static_cast<std::uint64_t>(e.Integer("seed", 0, 0, INT64_MAX));
    }
    if (has("require")) s.require = e.String("require", "all");
    if (has("channel")) s.channel = e.Choice("channel", "roll", {"altitude", "x", "y", "roll", "pitch", "yaw"});
    if (has("threads")) s.threads = static_cast<int>(e.Integer("threads", 0, 0, 64));
    if (has("arithmetic") && e.Has("arithmetic")) s.arithmetic = e.Choice("arithmetic", "float32", {"float32", "q15_16"});
    if (has("samples")) s.samples = static_cast<std::uint64_t>(e.Integer("samples", 20000, 0, 10000000));
    if (has("required")) s.required = e.Bool("required", true);
    if (has("paper_figures")) {
      const std::string f = e.Choice("paper_figures", "none", {"none", "case1", "case2"});
      s.paper_figures = f == "case1" ? PaperFigures::kCase1 : f == "case2" ? PaperFigures::kCase2 : PaperFigures::kNone;
      if (s.kind == StageKind::kCompare && s.paper_figures == PaperFigures::kCase2) {
        FailField("", e.Where("paper_figures") + where + ".paper_figures", "\"case2\"",
                  "\"none\" or \"case1\" on a compare stage (Case 2's figures are one flight's: a flight stage)");
      }
      if (s.kind == StageKind::kFlight && s.paper_figures == PaperFigures::kCase1) {
        FailField("", e.Where("paper_figures") + where + ".paper_figures", "\"case1\"",
                  "\"none\" or \"case2\" on a flight stage (Case 1's figures compare controllers: a compare stage)");
      }
    }
    e.Finish();
    c.stages.push_back(std::move(s));
  }
  r.Finish();
  return c;
}

}  // namespace

const char* StageKindName(StageKind k) noexcept { return Info(k).name; }

const char* PaperFiguresName(PaperFigures f) noexcept {
  switch (f) {
    case PaperFigures::kNone: return "none";
    case PaperFigures::kCase1: return "case1";
    case PaperFigures::kCase2: return "case2";
  }
  return "none";
}

std::string HashBytes(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + buf;
}

ReportConfig LoadReportConfig(const std::filesystem::path& path) {
  std::string text;
  try {
    text = ReadFileText(path);
  } catch (const IoError&) {
    throw ConfigError(path.string() + ": cannot read the report file");
  }
  ConfigReader r = ConfigReader::ParseFile(path);
  return Read(r, path, HashBytes(text));
}

ReportConfig LoadReportConfigFromString(const std::string& text, const std::filesystem::path& file) {
  ConfigReader r = ConfigReader::ParseString(text, file.string());
  return Read(r, file, HashBytes(text));
}

}  // namespace tricert::reports
