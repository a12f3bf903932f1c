#include "reports/report_document.h"

#include "common/errors.h"
#include "common/validate.h"

namespace tricert::reports {

using json = nlohmann::ordered_json;

void CheckReportDocument(const json& doc) {
  if (!doc.is_object() || !doc.contains("schema") || !doc["schema"].is_string()) {
    throw IoError("not a report document: no \"schema\" (expected \"" + std::string(kReportSchema) + "\")");
  }
  if (doc["schema"].get<std::string>() != kReportSchema) {
    throw IoError("schema = \"" + doc["schema"].get<std::string>() + "\": expected \"" + kReportSchema + "\"");
  }
  for (const char* key : {"report", "verdict", "requirements", "stages", "flights", "claims", "plots", "provenance"}) {
    if (!doc.contains(key)) throw IoError(std::string("report document without \"") + key + "\"");
  }
}

verify::Verdict VerdictField(const json& node, const char* key) {
  const json& v = node.at(key);
  const std::string text = v.is_string() ? v.get<std::string>() : v.dump();
  if (const auto verdict = verify::ParseVerdictName(text)) return *verdict;
  throw IoError(std::string(key) + " = " + text + ": expected pass, not_run, inconclusive or fail");
}

std::string ReportSummaryText(const json& doc) {
  std::string s = "report " + doc["report"]["name"].get<std::string>() + " (" + doc["report"]["file"].get<std::string>() + ", " +
                  doc["report"]["hash"].get<std::string>() + ")\n";
  for (const auto& st : doc["stages"]) {
    s += "  stage " + st["id"].get<std::string>() + " (" + st["kind"].get<std::string>() + "): ";
    if (st["status"] == "run") {
      s += std::string(verify::VerdictName(VerdictField(st, "verdict"))) + (st["deciding"].get<bool>() ? "" : " (not deciding)") + " in " + FormatMeasured(st["wall_s"].get<double>(), 3) + " s\n";
    } else {
      s += "not run: " + st["reason"].get<std::string>() + "\n";
    }
  }
  int shown = 0;
  for (const auto& q : doc["requirements"]) {
    const verify::Verdict v = VerdictField(q, "verdict");
    if (!q["required"].get<bool>() || v == verify::Verdict::kPass) continue;
    if (shown++ == 0) s += "  not passed (deciding):\n";
    s += "    " + std::string(verify::VerdictName(v)) + "  " + q["id"].get<std::string>() + ": " + q["summary"].get<std::string>() + "\n";
  }
  for (const auto& c : doc["claims"]) {
    s += "  claim " + c["id"].get<std::string>() + ": " + c["status"].get<std::string>() + " (" + c["found"].get<std::string>() + ")\n";
  }
  const json& t = doc["tally"];
  s += "report verdict: " + std::string(verify::VerdictName(VerdictField(doc, "verdict"))) + " (deciding requirements: " +
       std::to_string(t["pass"].get<int>()) + " pass, " + std::to_string(t["fail"].get<int>()) + " fail, " +
       std::to_string(t["inconclusive"].get<int>()) + " inconclusive, " + std::to_string(t["not_run"].get<int>()) + " not run)\n";
  return s;
}

}  // namespace tricert::reports
