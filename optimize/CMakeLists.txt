# The (improved) Aquila Optimizer and what it is judged with (doc 03, issue 15): the
# evaluator (budget in evaluations, a thread pool, the convergence history), AO and IAO,
# random search.
add_library(tricert_optimize optimizer.cc aquila.cc)
target_link_libraries(tricert_optimize PUBLIC tricert_common)
