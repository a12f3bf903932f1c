# Tests of the command-line program: they run the built binary (TRICERT_BINARY).
tricert_add_test(tools_cli_test SOURCES cli_test.cc LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(tools_cli_test tricert)
tricert_add_test(tools_numerics_cli_test SOURCES numerics_cli_test.cc LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(tools_numerics_cli_test tricert)
tricert_add_test(tools_report_cli_test SOURCES report_cli_test.cc LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(tools_report_cli_test tricert)
