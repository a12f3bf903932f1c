// End to end tests of `tricert report` (issue 14): a small report (Case 2's flight with its
// paper figures, the IAOBS gains, the BS gains made deciding so that one requirement must
// fail, a firmware stage not run) is run once by the built binary; then the JUnit file is
// validated against tests/reports/junit.xsd with xmllint, index.html is opened in headless
// Chromium, the planted failure is checked in result.json, junit.xml and index.html alike,
// and --from must give the same HTML and JUnit byte for byte.
//
// The browser check reads the DOM that Chromium dumps after the load event: the report's
// own inline script records there each image that did not load and each script error
// (reports/html_report.h). That is robust where scraping Chromium's log is not: its
// stderr carries unrelated noise (D-Bus, GPU) whose wording changes between versions,
// while an image's naturalWidth is 0 exactly when it failed to load. Chromium's
// --enable-logging=stderr output is scanned in addition, for the page's own console
// messages ("CONSOLE" lines), which must be absent.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

const std::string kSource = TRICERT_SOURCE_DIR;
const std::string kBinary = TRICERT_BINARY;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs a shell command; the exit status.
int Sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class ReportE2eTest : public ::testing::Test {
 protected:
  static fs::path root_, out_;
  static int rc_;

  static void SetUpTestSuite() {
    root_ = fs::path(::testing::TempDir()) / ("tricert_report_e2e_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    out_ = root_ / "out";
    Write(root_ / "small.toml",
          "name = \"e2e\"\n"
          "[[stage]]\nid = \"case2\"\nkind = \"flight\"\nscenario = \"" + kSource + "/scenarios/paper_case2.toml\"\n"
          "paper_figures = \"case2\"\n"
          "[[stage]]\nid = \"gains_iaobs\"\nkind = \"gains\"\nscenario = \"" + kSource + "/scenarios/paper_case1.toml\"\n"
          "gains = \"IAOBS\"\n"
          "# planted: the paper's BS gains (rho = 0) made deciding, so one requirement must fail\n"
          "[[stage]]\nid = \"gains_bs\"\nkind = \"gains\"\nscenario = \"" + kSource + "/scenarios/paper_case1.toml\"\n"
          "gains = \"BS\"\n"
          "[[stage]]\nid = \"firmware_check\"\nkind = \"firmware_check\"\nscenario = \"" + kSource +
          "/scenarios/paper_case1.toml\"\n"
          "[[stage]]\nid = \"certify_case2\"\nkind = \"certify\"\nscenario = \"" + kSource +
          "/scenarios/paper_case2.toml\"\nrequired = false\n");
    rc_ = Sh(Quote(kBinary) + " report " + Quote((root_ / "small.toml").string()) + " --out " + Quote(out_.string()) + " > " +
             Quote((root_ / "stdout.txt").string()) + " 2>&1");
  }

  static json Doc() { return json::parse(Read(out_ / "result.json")); }
};
fs::path ReportE2eTest::root_, ReportE2eTest::out_;
int ReportE2eTest::rc_ = -1;

TEST_F(ReportE2eTest, ThePlantedFailureFailsTheReportInJsonHtmlAndJunit) {
  // GIVEN the report with the BS gains deciding  THEN it exits 1 (a requirement failed)
  ASSERT_EQ(rc_, 1) << Read(root_ / "stdout.txt");
  const json doc = Doc();
  EXPECT_EQ(doc["schema"], "tricert.report/1");
  EXPECT_EQ(doc["verdict"], "fail");
  bool found = false;
  for (const auto& q : doc["requirements"]) {
    if (q["id"] == "gains_bs.GAINS") {
      found = true;
      EXPECT_EQ(q["verdict"], "fail");
      EXPECT_TRUE(q["required"].get<bool>());
    }
    if (q["id"] == "gains_iaobs.GAINS") EXPECT_EQ(q["verdict"], "pass");
    // the Cortex-M7 build in QEMU: the set-up installs the cross tools, so it runs
    if (q["id"] == "firmware_check.FIRMWARE") EXPECT_EQ(q["verdict"], "pass") << q["summary"];
  }
  EXPECT_TRUE(found);
  // the cascade certificate's stage: its requirements (not deciding here), its file and its claim
  int cert = 0;
  for (const auto& q : doc["requirements"]) {
    const std::string id = q["id"];
    if (id.rfind("certify_case2.CERT-", 0) == 0) {
      ++cert;
      EXPECT_FALSE(q["required"].get<bool>());
      EXPECT_EQ(q["evidence"]["file"], "stages/certify_case2/certificate.json");
    }
  }
  EXPECT_EQ(cert, 4);  // altitude, x, y, CASCADE
  EXPECT_TRUE(fs::exists(out_ / "stages" / "certify_case2" / "certificate.json"));
  bool claim = false;
  for (const auto& c : doc["claims"]) claim = claim || c["id"] == "THEOREM1-COMPOSITE-certify_case2";
  EXPECT_TRUE(claim);
  const std::string junit = Read(out_ / "junit.xml");
  EXPECT_TRUE(std::regex_search(junit, std::regex("name=\"gains_bs\\.GAINS\" time=\"0\">\\s*<failure type=\"fail\"")));
  EXPECT_TRUE(std::regex_search(junit, std::regex("name=\"gains_iaobs\\.GAINS\" time=\"0\"/>")));
  EXPECT_TRUE(std::regex_search(junit, std::regex("name=\"firmware_check\\.FIRMWARE\" time=\"0\"/>")));
  const std::string html = Read(out_ / "index.html");
  const auto not_passed = html.find("Deciding requirements that did not pass");
  const auto stages = html.find("<h2 id=\"stages\">");
  ASSERT_NE(not_passed, std::string::npos);
  const std::string first = html.substr(not_passed, stages - not_passed);
  EXPECT_NE(first.find("<span class=\"v v-fail\">FAIL</span></td><td><a href=\"#req-gains_bs.GAINS\">"), std::string::npos);
  EXPECT_EQ(first.find("#req-firmware_check.FIRMWARE"), std::string::npos);
  EXPECT_EQ(first.find("#req-gains_iaobs.GAINS"), std::string::npos);
  EXPECT_NE(html.find("<title>tricert report e2e: fail</title>"), std::string::npos);
}

TEST_F(ReportE2eTest, JunitValidatesAgainstTheSchema) {
  ASSERT_TRUE(fs::exists(out_ / "junit.xml")) << Read(root_ / "stdout.txt");
  EXPECT_EQ(Sh("xmllint --noout --schema " + Quote(kSource + "/tests/reports/junit.xsd") + " " + Quote((out_ / "junit.xml").string()) +
               " 2> " + Quote((root_ / "xmllint.txt").string())),
            0)
      << Read(root_ / "xmllint.txt");
  // and a broken file does not (the validation can fail)
  Write(root_ / "bad.xml", "<testsuites name=\"x\"><testsuite/></testsuites>\n");
  EXPECT_NE(Sh("xmllint --noout --schema " + Quote(kSource + "/tests/reports/junit.xsd") + " " + Quote((root_ / "bad.xml").string()) +
               " 2>/dev/null"),
            0);
}

TEST_F(ReportE2eTest, FromRendersTheSameHtmlAndJunitByteForByte) {
  const fs::path again = root_ / "again";
  const int rc = Sh(Quote(kBinary) + " report --from " + Quote((out_ / "result.json").string()) + " --out " + Quote(again.string()) +
                    " > " + Quote((root_ / "from.txt").string()) + " 2>&1");
  EXPECT_EQ(rc, 1) << Read(root_ / "from.txt");
  EXPECT_EQ(Read(again / "index.html"), Read(out_ / "index.html"));
  EXPECT_EQ(Read(again / "junit.xml"), Read(out_ / "junit.xml"));
  for (const auto& p : Doc()["plots"]) EXPECT_TRUE(fs::file_size(again / p["file"].get<std::string>()) > 0) << p["id"];
  // a verdict flipped in result.json shows in what --from renders: the renderers read the document
  json doc = Doc();
  for (auto& q : doc["requirements"]) {
    if (q["id"] == "gains_iaobs.GAINS") q["verdict"] = "inconclusive";
    if (q["id"] == "firmware_check.FIRMWARE") {  // a stage that could not run: skipped, never a pass
      q["verdict"] = "not_run";
      q["summary"] = "not run: qemu-system-arm not found";
    }
  }
  Write(out_ / "flipped.json", doc.dump(2));  // beside the files it names
  EXPECT_EQ(Sh(Quote(kBinary) + " report --from " + Quote((out_ / "flipped.json").string()) + " --out " +
               Quote((root_ / "flipped").string()) + " > /dev/null 2>&1"),
            1);
  EXPECT_NE(Read(root_ / "flipped" / "junit.xml").find("name=\"gains_iaobs.GAINS\" time=\"0\">\n      <failure type=\"inconclusive\""),
            std::string::npos);
  EXPECT_NE(Read(root_ / "flipped" / "index.html").find("INCONCLUSIVE</span></td><td><a href=\"#req-gains_iaobs.GAINS\""),
            std::string::npos);
  EXPECT_TRUE(std::regex_search(Read(root_ / "flipped" / "junit.xml"),
                                std::regex("name=\"firmware_check\\.FIRMWARE\" time=\"0\">\\s*<skipped message=\"not run: ")));
  EXPECT_NE(Read(root_ / "flipped" / "index.html").find("#req-firmware_check.FIRMWARE"), std::string::npos);
  // away from the files it names, a plot cannot be drawn: an error naming the plot, exit 2
  fs::copy_file(out_ / "flipped.json", root_ / "alone.json", fs::copy_options::overwrite_existing);
  EXPECT_EQ(Sh(Quote(kBinary) + " report --from " + Quote((root_ / "alone.json").string()) + " --out " +
               Quote((root_ / "alone").string()) + " > /dev/null 2> " + Quote((root_ / "alone.txt").string())),
            2);
  EXPECT_NE(Read(root_ / "alone.txt").find("plot 'case2-paper-trajectory': cannot read its data"), std::string::npos)
      << Read(root_ / "alone.txt");
}

TEST_F(ReportE2eTest, LoadsInHeadlessChromiumWithEveryImageAndNoError) {
  ASSERT_TRUE(fs::exists(out_ / "index.html")) << Read(root_ / "stdout.txt");
  const std::string flags = "--headless --no-sandbox --disable-gpu --disable-background-networking --no-first-run";
  const fs::path profile = root_ / "profile-dom", profile2 = root_ / "profile-shot";
  const std::string url = "file://" + fs::absolute(out_ / "index.html").string();
  ASSERT_EQ(Sh("timeout 120 chromium " + flags + " --user-data-dir=" + Quote(profile.string()) +
               " --enable-logging=stderr --v=0 --dump-dom " + Quote(url) + " > " + Quote((root_ / "dom.html").string()) + " 2> " +
               Quote((root_ / "chromium.log").string())),
            0)
      << Read(root_ / "chromium.log");
  const std::string dom = Read(root_ / "dom.html");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("<body data-images=\"(\\d+)\" data-images-failed=\"([^\"]*)\" data-errors=\"([^\"]*)\" data-loaded=\"yes\">")))
      << dom.substr(0, 2000);
  EXPECT_EQ(std::stoul(m[1].str()), Doc()["plots"].size());
  EXPECT_EQ(m[2].str(), "") << "images that did not load";
  EXPECT_EQ(m[3].str(), "") << "script errors";
  EXPECT_EQ(Read(root_ / "chromium.log").find(":CONSOLE("), std::string::npos) << Read(root_ / "chromium.log");
  // the screenshot of the first screen
  const fs::path shot = root_ / "first-screen.png";
  ASSERT_EQ(Sh("timeout 120 chromium " + flags + " --user-data-dir=" + Quote(profile2.string()) + " --window-size=1280,900 --screenshot=" +
               Quote(shot.string()) + " " + Quote(url) + " > /dev/null 2>&1"),
            0);
  EXPECT_GT(fs::file_size(shot), 10000u);
  // and the check can fail: a page with a missing image is caught
  Write(out_ / "broken.html", "<!DOCTYPE html><html><head>" + Read(out_ / "index.html").substr(Read(out_ / "index.html").find("<script>"),
                                                                                                 Read(out_ / "index.html").find("</script>") + 9 -
                                                                                                     Read(out_ / "index.html").find("<script>")) +
                                  "</head><body><img src=\"plots/missing.svg\"></body></html>");
  ASSERT_EQ(Sh("timeout 120 chromium " + flags + " --user-data-dir=" + Quote((root_ / "profile-broken").string()) + " --dump-dom " +
               Quote("file://" + fs::absolute(out_ / "broken.html").string()) + " > " + Quote((root_ / "broken-dom.html").string()) +
               " 2>/dev/null"),
            0);
  EXPECT_NE(Read(root_ / "broken-dom.html").find("data-images-failed=\"plots/missing.svg\""), std::string::npos);
  fs::remove(out_ / "broken.html");
}

}  // namespace
