# The (improved) Aquila Optimizer and what it is judged with (doc 03, issue 15): the
# evaluator (budget in evaluations, a thread pool, the convergence history), AO and IAO,
# random search.
add_library(tricert_optimize optimizer.cc aquila.cc)
target_link_libraries(tricert_optimize PUBLIC tricert_common)
# Gain tuning (issue 15): the objective of doc 03 (one closed-loop flight per evaluation)
# and the per-channel searches; apart from tricert_optimize so that the optimisers and
# their benchmarks do not link the simulator and the verifier.
add_library(tricert_tuning tuning.cc)
target_link_libraries(tricert_tuning PUBLIC tricert_optimize tricert_verify tricert_sim tricert_common)
