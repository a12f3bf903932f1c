#include "reports/junit_writer.h"

#include <cstdio>
#include <map>
#include <vector>

#include "reports/report_document.h"

namespace tricert::reports {

using json = nlohmann::ordered_json;
using verify::Verdict;

std::string XmlEscape(const std::string& text) {
  std::string s;
  s.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': s += "&amp;"; break;
      case '<': s += "&lt;"; break;
      case '>': s += "&gt;"; break;
      case '"': s += "&quot;"; break;
      case '\'': s += "&#39;"; break;
      default:
        // control characters other than tab and newline are not XML 1.0
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') {
          s += ' ';
        } else {
          s += c;
        }
    }
  }
  return s;
}

namespace {

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

}  // namespace

std::string JunitXml(const json& doc) {
  CheckReportDocument(doc);
  struct Suite {
    std::string cases;
    int tests{0}, failures{0}, skipped{0};
    double time{0};
  };
  std::vector<std::string> order;
  std::map<std::string, Suite> suites;
  for (const auto& st : doc["stages"]) {
    const std::string id = st["id"].get<std::string>();
    order.push_back(id);
    suites[id].time = st["wall_s"].get<double>();
  }
  int tests = 0, failures = 0, skipped = 0;
  for (const auto& q : doc["requirements"]) {
    const std::string stage = q["stage"].get<std::string>();
    Suite& s = suites[stage];
    const Verdict v = VerdictField(q, "verdict");
    const bool required = q["required"].get<bool>();
    const std::string evidence = "requires: " + q["requires"].get<std::string>() + "\nsource: " + q["source"].get<std::string>() +
                                 "\ncheck: " + q["check"].get<std::string>() + "\nfound: " + q["summary"].get<std::string>() +
                                 "\nevidence: " + q["evidence"]["file"].get<std::string>() + " " + q["evidence"]["field"].get<std::string>();
    std::string c = "    <testcase classname=\"tricert." + XmlEscape(stage) + "\" name=\"" + XmlEscape(q["id"].get<std::string>()) +
                    "\" time=\"0\"";
    ++s.tests;
    if (required && (v == Verdict::kFail || v == Verdict::kInconclusive)) {
      ++s.failures;
      c += ">\n      <failure type=\"" + std::string(verify::VerdictName(v)) + "\" message=\"" + XmlEscape(q["summary"].get<std::string>()) +
           "\">" + XmlEscape(evidence) + "</failure>\n    </testcase>\n";
    } else if (required && v == Verdict::kNotRun) {
      ++s.skipped;
      c += ">\n      <skipped message=\"" + XmlEscape(q["summary"].get<std::string>()) + "\"/>\n    </testcase>\n";
    } else if (!required) {
      c += ">\n      <system-out>" + XmlEscape("not deciding; verdict " + std::string(verify::VerdictName(v)) + "\n" + evidence) +
           "</system-out>\n    </testcase>\n";
    } else {
      c += "/>\n";
    }
    s.cases += c;
  }
  double time = 0;
  std::string body;
  for (const auto& id : order) {
    const Suite& s = suites[id];
    tests += s.tests;
    failures += s.failures;
    skipped += s.skipped;
    time += s.time;
    body += "  <testsuite name=\"" + XmlEscape(id) + "\" tests=\"" + std::to_string(s.tests) + "\" failures=\"" +
            std::to_string(s.failures) + "\" errors=\"0\" skipped=\"" + std::to_string(s.skipped) + "\" time=\"" + Seconds(s.time) +
            "\">\n" + s.cases + "  </testsuite>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"" +
         XmlEscape("tricert report " + doc["report"]["name"].get<std::string>()) + "\" tests=\"" + std::to_string(tests) +
         "\" failures=\"" + std::to_string(failures) + "\" errors=\"0\" skipped=\"" + std::to_string(skipped) + "\" time=\"" +
         Seconds(time) + "\">\n" + body + "</testsuites>\n";
}

}  // namespace tricert::reports
