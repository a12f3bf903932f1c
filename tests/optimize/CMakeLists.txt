# The optimiser benchmark (optimize/, issue 15): the shifted rotated functions and CEC 2014,
# pagmo2's peers held to the budget, the statistics.
tricert_add_test(optimize_benchmark_functions_test SOURCES benchmark_functions_test.cc LIBS tricert_optimize Pagmo::pagmo)
tricert_add_test(optimize_peers_test SOURCES peers_test.cc LIBS tricert_optimize)
tricert_add_test(optimize_optbench_test SOURCES optbench_test.cc LIBS tricert_optimize)
