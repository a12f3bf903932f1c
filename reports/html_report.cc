#include "reports/html_report.h"

#include <cstdio>
#include <string>

#include "common/validate.h"
#include "reports/junit_writer.h"
#include "reports/report_document.h"

namespace tricert::reports {

namespace {

using json = nlohmann::ordered_json;
using verify::Verdict;

std::string E(const std::string& s) { return XmlEscape(s); }
std::string S(const json& j) { return j.is_string() ? j.get<std::string>() : j.dump(); }

/// The verdict as the report shows it, from one place: label and CSS class.
std::string Badge(Verdict v) {
  const char* name = verify::VerdictName(v);
  const char* label = v == Verdict::kPass ? "PASS" : v == Verdict::kFail ? "FAIL" : v == Verdict::kInconclusive ? "INCONCLUSIVE" : "NOT RUN";
  return std::string("<span class=\"v v-") + name + "\">" + label + "</span>";
}

std::string ClaimBadge(const std::string& status) {
  const char* label = status == "supported" ? "supported" : status == "contradicted" ? "contradicted" : "not checked";
  return "<span class=\"c c-" + E(status) + "\">" + label + "</span>";
}

constexpr const char* kStyle = R"(body{font-family:sans-serif;margin:1.2em 2em;color:#111;max-width:1200px}
h1{font-size:1.5em;margin:.2em 0}h2{font-size:1.2em;border-bottom:1px solid #999;margin-top:1.6em}
table{border-collapse:collapse;margin:.5em 0;font-size:.9em}td,th{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top}
th{background:#eee}.v,.c{font-weight:bold;padding:0 .4em;border-radius:3px;white-space:nowrap}
.v-pass,.c-supported{background:#cfc;color:#060}.v-fail,.c-contradicted{background:#fcc;color:#900}
.v-inconclusive{background:#ffd9a0;color:#850}.v-not_run,.c-not_checked{background:#ddd;color:#333}
.big{font-size:1.3em}.muted{color:#555}.cfg td:first-child{font-weight:bold}
figure{margin:1em 0;page-break-inside:avoid}figure img{width:100%;max-width:1000px;border:1px solid #ccc}
figcaption{font-size:.9em;color:#333}code{font-size:.9em}
@media print{body{margin:0;max-width:none}h2{page-break-before:auto}a{color:#000;text-decoration:none}}
)";

constexpr const char* kScript = R"(<script>
window.__errors=[];window.addEventListener('error',function(e){window.__errors.push(String(e.message||e.type));});
window.addEventListener('load',function(){var bad=[];var imgs=document.images;
for(var i=0;i<imgs.length;i++){if(!imgs[i].complete||imgs[i].naturalWidth===0){bad.push(imgs[i].getAttribute('src'));}}
document.body.setAttribute('data-images',String(imgs.length));document.body.setAttribute('data-images-failed',bad.join(' '));
document.body.setAttribute('data-errors',window.__errors.join(' | '));document.body.setAttribute('data-loaded','yes');});
</script>
)";

std::string Figures(const json& doc, const std::string& section) {
  std::string h;
  for (const auto& p : doc["plots"]) {
    if (p["section"] != section) continue;
    h += "<figure id=\"plot-" + E(S(p["id"])) + "\"><img src=\"" + E(S(p["file"])) + "\" alt=\"" + E(S(p["title"])) +
         "\"><figcaption>" + E(S(p["title"])) + " (<code>" + E(S(p["file"])) + "</code>)</figcaption></figure>\n";
  }
  return h;
}

}  // namespace

std::string HtmlReport(const json& doc) {
  CheckReportDocument(doc);
  const Verdict verdict = VerdictField(doc, "verdict");
  const json& rep = doc["report"];
  const json& prov = doc["provenance"];
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>tricert report " + E(S(rep["name"])) +
                  ": " + verify::VerdictName(verdict) + "</title>\n<style>" + kStyle + "</style>\n" + kScript + "</head>\n<body>\n";
  // First screen: verdict, configuration, tally, what did not pass.
  h += "<h1>tricert compliance report: " + E(S(rep["name"])) + " <span class=\"big\">" + Badge(verdict) + "</span></h1>\n";
  h += "<p class=\"muted\">" + E(S(rep["description"])) + "</p>\n";
  h += "<table class=\"cfg\"><tr><td>configuration</td><td><code>" + E(S(rep["file"])) + "</code> " + E(S(rep["hash"])) +
       "</td></tr><tr><td>tool</td><td>tricert " + E(S(prov["version"])) + ", git " + E(S(prov["git_revision"])) +
       "</td></tr><tr><td>exit code</td><td>" + S(doc["exit_code"]) + "</td></tr><tr><td>deciding requirements</td><td>";
  for (Verdict v : verify::kAllVerdicts) h += Badge(v) + " " + S(doc["tally"][verify::VerdictName(v)]) + " &nbsp; ";
  h += "</td></tr></table>\n";
  std::string rows;
  for (const auto& q : doc["requirements"]) {
    const Verdict v = VerdictField(q, "verdict");
    if (!q["required"].get<bool>() || v == Verdict::kPass) continue;
    rows += "<tr><td>" + Badge(v) + "</td><td><a href=\"#req-" + E(S(q["id"])) + "\">" + E(S(q["id"])) + "</a></td><td>" +
            E(S(q["summary"])) + "</td></tr>\n";
  }
  h += "<h2 id=\"not-passed\">Deciding requirements that did not pass</h2>\n";
  h += rows.empty() ? "<p>None: every deciding requirement passed.</p>\n"
                    : "<table><tr><th>verdict</th><th>requirement</th><th>reason</th></tr>\n" + rows + "</table>\n";
  h += "<h2 id=\"stages\">Stages</h2>\n<table><tr><th>stage</th><th>kind</th><th>verdict</th><th>wall [s]</th><th>note</th></tr>\n";
  for (const auto& st : doc["stages"]) {
    const bool run = st["status"] == "run";
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.2f", st["wall_s"].get<double>());
    h += "<tr><td>" + E(S(st["title"])) + " <span class=\"muted\">(" + E(S(st["id"])) + ")</span></td><td>" + E(S(st["kind"])) +
         "</td><td>" + Badge(run ? VerdictField(st, "verdict") : Verdict::kNotRun) +
         (st["deciding"].get<bool>() ? "" : " <span class=\"muted\">not deciding</span>") + "</td><td>" + (run ? wall : "") + "</td><td>" +
         (run ? std::string() : "not run: " + E(S(st["reason"]))) + "</td></tr>\n";
  }
  h += "</table>\n";
  // The paper's claims.
  h += "<h2 id=\"claims\">The paper's claims and what this run found</h2>\n<table><tr><th>claim</th><th>paper</th><th>rule</th>"
       "<th>found</th><th>status</th></tr>\n";
  for (const auto& c : doc["claims"]) {
    std::string ev;
    for (const auto& e : c["evidence"]) ev += " <code>" + E(S(e)) + "</code>";
    h += "<tr><td>" + E(S(c["id"])) + "</td><td>" + E(S(c["paper"])) + "</td><td>" + E(S(c["rule"])) + "</td><td>" + E(S(c["found"])) +
         (ev.empty() ? "" : "<br><span class=\"muted\">evidence:" + ev + "</span>") + "</td><td>" + ClaimBadge(S(c["status"])) +
         "</td></tr>\n";
  }
  h += "</table>\n";
  h += "<h2 id=\"paper-figures\">The paper's figures, redrawn from this run</h2>\n" + Figures(doc, "paper");
  h += "<h2 id=\"flights\">Flights</h2>\n<table><tr><th>stage</th><th>controller</th><th>mode</th><th>plant</th><th>verdict</th>"
       "<th>barriers</th><th>largest |e1|/kb</th><th>files</th></tr>\n";
  for (const auto& f : doc["flights"]) {
    double worst = 0;
    std::string at;
    for (const auto& c : f["channels"]) {
      if (c["max_barrier_ratio"].get<double>() >= worst) worst = c["max_barrier_ratio"].get<double>(), at = S(c["name"]);
    }
    h += "<tr><td>" + E(S(f["stage"])) + "</td><td>" + E(S(f["controller"])) + (f["candidate"].get<bool>() ? "" : " (baseline)") +
         "</td><td>" + E(S(f["mode"])) + "</td><td>" + E(S(f["plant"])) + "</td><td>" + Badge(VerdictField(f, "verdict")) + "</td><td>" +
         Badge(VerdictField(f, "barrier_verdict")) + "</td><td>" + FormatMeasured(worst, 3) + " (" + E(at) + ")</td><td><code>" +
         E(S(f["dir"])) + "/</code></td></tr>\n";
  }
  h += "</table>\n" + Figures(doc, "flights");
  const std::string mc = Figures(doc, "montecarlo");
  if (!mc.empty()) h += "<h2 id=\"montecarlo\">Monte-Carlo campaigns</h2>\n" + mc;
  const std::string nu = Figures(doc, "numerics");
  if (!nu.empty()) h += "<h2 id=\"numerics\">Firmware numerics</h2>\n" + nu;
  // Traceability.
  h += "<h2 id=\"traceability\">Traceability: requirement, check, evidence, verdict</h2>\n<p class=\"muted\">Evidence files are "
       "relative to the folder of result.json. A requirement that does not decide (a baseline's) is shown with its verdict.</p>\n"
       "<table><tr><th>requirement</th><th>requires (source)</th><th>check</th><th>evidence</th><th>verdict</th><th>found</th></tr>\n";
  for (const auto& q : doc["requirements"]) {
    h += "<tr id=\"req-" + E(S(q["id"])) + "\"><td>" + E(S(q["id"])) + "</td><td>" + E(S(q["requires"])) + " <span class=\"muted\">(" +
         E(S(q["source"])) + ")</span></td><td>" + E(S(q["check"])) + "</td><td><code>" + E(S(q["evidence"]["file"])) + "</code> " +
         E(S(q["evidence"]["field"])) + "</td><td>" + Badge(VerdictField(q, "verdict")) +
         (q["required"].get<bool>() ? "" : " <span class=\"muted\">not deciding</span>") + "</td><td>" + E(S(q["summary"])) + "</td></tr>\n";
  }
  h += "</table>\n";
  // Provenance.
  h += "<h2 id=\"provenance\">Provenance</h2>\n<table class=\"cfg\">\n";
  for (const auto& [k, v] : prov.items()) {
    std::string text;
    if (v.is_object()) {
      for (const auto& [a, b] : v.items()) text += E(a) + " " + E(S(b)) + "; ";
    } else if (v.is_array()) {
      for (const auto& x : v) {
        std::string line;
        for (const auto& [a, b] : x.items()) line += E(a) + " " + E(S(b)) + ", ";
        text += line + "<br>";
      }
    } else {
      text = E(S(v));
    }
    h += "<tr><td>" + E(k) + "</td><td>" + text + "</td></tr>\n";
  }
  h += "</table>\n</body>\n</html>\n";
  return h;
}

}  // namespace tricert::reports
