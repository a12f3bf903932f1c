# GoogleTest suites of optimize/ (issue 15): the Aquila Optimizer and its initialisation; the
# benchmark (the shifted rotated functions and CEC 2014, pagmo2's peers held to the budget,
# the statistics, and `tricert optbench` end to end).
tricert_add_test(optimize_aquila_test SOURCES aquila_test.cc LIBS tricert_optimize)
tricert_add_test(optimize_benchmark_functions_test SOURCES benchmark_functions_test.cc LIBS tricert_optimize Pagmo::pagmo)
tricert_add_test(optimize_peers_test SOURCES peers_test.cc LIBS tricert_optimize)
tricert_add_test(optimize_optbench_test SOURCES optbench_test.cc LIBS tricert_optimize)
tricert_add_test(optimize_optbench_cli_test SOURCES optbench_cli_test.cc LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(optimize_optbench_cli_test tricert)
