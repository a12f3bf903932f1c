# The (improved) Aquila Optimizer and what it is judged with (doc 03, issue 15): the
# evaluator (budget in evaluations, a thread pool, the convergence history), AO and IAO,
# random search; the shifted rotated test functions and CEC 2014 (pagmo2), pagmo2's peers
# held to the same budget, and the benchmark suite with its statistics.
add_library(tricert_optimize optimizer.cc aquila.cc benchmark_functions.cc peers.cc optbench.cc)
target_link_libraries(tricert_optimize PUBLIC tricert_common PRIVATE Pagmo::pagmo Eigen3::Eigen)
