#pragma once
/// @file
/// junit.xml of `tricert report`, rendered from the report document (result.json): one
/// <testsuite> per stage, one <testcase> per requirement (classname tricert.<stage>, name
/// the requirement id). A deciding requirement that failed or is inconclusive is a
/// <failure> (type "fail" or "inconclusive") whose text is its evidence (what it requires,
/// what was found, the evidence file and field); a deciding one that did not run is
/// <skipped> with the reason. A requirement that does not decide (a baseline) passes as a
/// test case and says its verdict in <system-out>. The schema the tests validate against is
/// tests/reports/junit.xsd.

#include <string>

#include <nlohmann/json.hpp>

namespace tricert::reports {

std::string JunitXml(const nlohmann::ordered_json& doc);

/// `text` with & < > " ' escaped (XML and HTML attribute and text content).
std::string XmlEscape(const std::string& text);

}  // namespace tricert::reports
