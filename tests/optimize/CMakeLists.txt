# GoogleTest suites of optimize/ (doc 00: one test file per source file).
# The gain tuner (issue 15): the objective, its penalties, the seed across threads, the
# gain-set file round trip through the scenario loader and the [tune] table's errors.
tricert_add_test(optimize_tuning_test SOURCES tuning_test.cc LIBS tricert_tuning tricert_tune_writer)
# `tricert tune` through the built binary (label e2e, as tests/tools).
tricert_add_test(optimize_tune_cli_test SOURCES tune_cli_test.cc LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(optimize_tune_cli_test tricert)
