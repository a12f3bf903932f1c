# The (improved) Aquila Optimizer and what it is judged with (doc 03, issue 15): the
# evaluator (budget in evaluations, a thread pool, the convergence history), AO and IAO,
# random search; the shifted rotated test functions and CEC 2014 (pagmo2), pagmo2's peers
# held to the same budget, and the benchmark suite with its statistics.
add_library(tricert_optimize optimizer.cc aquila.cc benchmark_functions.cc peers.cc optbench.cc)
target_link_libraries(tricert_optimize PUBLIC tricert_common PRIVATE Pagmo::pagmo Eigen3::Eigen)
# Gain tuning (issue 15): the objective of doc 03 (one closed-loop flight per evaluation)
# and the per-channel searches; apart from tricert_optimize so that the optimisers and
# their benchmarks do not link the simulator and the verifier.
add_library(tricert_tuning tuning.cc)
target_link_libraries(tricert_tuning PUBLIC tricert_optimize tricert_verify tricert_sim tricert_common)
