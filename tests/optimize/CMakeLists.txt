# GoogleTest suites of optimize/ (issue 15): the Aquila Optimizer and its initialisation; the
# benchmark (the shifted rotated functions and CEC 2014, pagmo2's peers held to the budget,
# the statistics, and `tricert optbench` end to end).
tricert_add_test(optimize_aquila_test SOURCES aquila_test.cc LIBS tricert_optimize)
tricert_add_test(optimize_benchmark_functions_test SOURCES benchmark_functions_test.cc LIBS tricert_optimize Pagmo::pagmo)
tricert_add_test(optimize_peers_test SOURCES peers_test.cc LIBS tricert_optimize)
tricert_add_test(optimize_optbench_test SOURCES optbench_test.cc LIBS tricert_optimize)
tricert_add_test(optimize_optbench_cli_test SOURCES optbench_cli_test.cc LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(optimize_optbench_cli_test tricert)
# The gain tuner (issue 15): the objective, its penalties, the seed across threads, the
# gain-set file round trip through the scenario loader and the [tune] table's errors.
tricert_add_test(optimize_tuning_test SOURCES tuning_test.cc LIBS tricert_tuning tricert_tune_writer)
# `tricert tune` through the built binary (label e2e, as tests/tools).
tricert_add_test(optimize_tune_cli_test SOURCES tune_cli_test.cc LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(optimize_tune_cli_test tricert)
