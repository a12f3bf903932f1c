#include "verify/verdict.h"

#include <algorithm>

#include "common/errors.h"
#include "model/control_plant.h"

namespace tricert::verify {

const char* VerdictName(Verdict v) noexcept {
  switch (v) {
    case Verdict::kPass: return "pass";
    case Verdict::kNotRun: return "not_run";
    case Verdict::kInconclusive: return "inconclusive";
    case Verdict::kFail: return "fail";
  }
  return "?";
}

std::optional<Verdict> ParseVerdictName(std::string_view name) noexcept {
  for (Verdict v : kAllVerdicts) {
    if (name == VerdictName(v)) return v;
  }
  return std::nullopt;
}

const std::vector<std::string>& RequirementFamilies() {
  static const std::vector<std::string> kFamilies = {"BLF", "LYAP", "GAIN", "INT-BUDGET", "ALLOC", "ATTAIN", "TRANS"};
  return kFamilies;
}

namespace {

bool IsPerChannelFamily(std::string_view f) { return f == "BLF" || f == "LYAP" || f == "GAIN"; }

bool IsKnownId(std::string_view id) {
  for (const std::string& f : RequirementFamilies()) {
    if (id == f) return true;
    if (IsPerChannelFamily(f) && id.size() > f.size() + 1 && id.substr(0, f.size()) == f && id[f.size()] == '-') {
      const std::string_view ch = id.substr(f.size() + 1);
      for (int i = 0; i < 6; ++i) {
        if (ch == model::ChannelName(i)) return true;
      }
    }
  }
  return false;
}

}  // namespace

RequirementFilter RequirementFilter::Parse(std::string_view list, std::string_view field) {
  RequirementFilter f;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    std::string_view e = list.substr(start, comma - start);
    while (!e.empty() && e.front() == ' ') e.remove_prefix(1);
    while (!e.empty() && e.back() == ' ') e.remove_suffix(1);
    if (e == "all" && list.find(',') == std::string_view::npos) return RequirementFilter{};
    if (!IsKnownId(e)) {
      std::string accepted;
      for (const std::string& fam : RequirementFamilies()) {
        accepted += (accepted.empty() ? "" : ", ") + fam + (IsPerChannelFamily(fam) ? " (or " + fam + "-<channel>)" : "");
      }
      throw ConfigError(std::string(field) + " = \"" + std::string(list) + "\": entry \"" + std::string(e) +
                        "\" is not a requirement; expected a comma-separated list of " + accepted +
                        ", or \"all\" (channels: altitude, x, y, roll, pitch, yaw)");
    }
    f.entries_.emplace_back(e);
    start = comma + 1;
  }
  return f;
}

bool RequirementFilter::Selects(std::string_view id) const {
  if (entries_.empty()) return true;
  for (const std::string& e : entries_) {
    if (id == e) return true;
    if (id.size() > e.size() && id.substr(0, e.size()) == e && id[e.size()] == '-' && IsPerChannelFamily(e)) return true;
  }
  return false;
}

void ApplyFilter(const RequirementFilter& filter, std::vector<Requirement>* requirements) {
  for (Requirement& q : *requirements) q.required = filter.Selects(q.id);
}

Verdict Decide(const std::vector<Requirement>& requirements) {
  Verdict v = Verdict::kPass;
  for (const Requirement& q : requirements) {
    if (q.required) v = Worst(v, q.verdict);
  }
  return v;
}

Verdict WorstOfKind(const std::vector<Requirement>& requirements, RequirementKind kind) {
  bool any = false;
  Verdict v = Verdict::kPass;
  for (const Requirement& q : requirements) {
    if (q.kind != kind) continue;
    any = true;
    v = Worst(v, q.verdict);
  }
  return any ? v : Verdict::kNotRun;
}

}  // namespace tricert::verify
