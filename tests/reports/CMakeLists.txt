tricert_add_test(reports_verdict_test SOURCES verdict_test.cc LIBS tricert_reports)
tricert_add_test(reports_compare_writer_test SOURCES compare_writer_test.cc LIBS tricert_reports)
tricert_add_test(reports_report_config_test SOURCES report_config_test.cc LIBS tricert_reports)
# The report end to end: the built binary, xmllint (libxml2-utils) and headless Chromium.
tricert_add_test(reports_report_e2e_test SOURCES report_e2e_test.cc LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(reports_report_e2e_test tricert)
