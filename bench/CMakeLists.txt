# Google Benchmark programs (doc 02 s3: integrator measurements).
find_package(benchmark REQUIRED)  # benchmark::benchmark (Debian libbenchmark-dev 1.7.1)

# One closed-loop Case 1 flight per mode and integrator, SUNDIALS against the Boost.Odeint
# dopri5 peer on the same right-hand side. Run from anywhere: the scenario path is compiled in
# (override with --scenario=FILE).
add_executable(tricert_bench_closed_loop bench_closed_loop.cc)
target_link_libraries(tricert_bench_closed_loop PRIVATE tricert_verify benchmark::benchmark Boost::headers)
target_compile_definitions(tricert_bench_closed_loop PRIVATE TRICERT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(tricert_bench_closed_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The interval proof of the decay inequality (issue 4 item 7, issue 10 item 3): tricert prove
# end to end for paper_case1 roll, proof time and boxes per second, the enclosure and cos/sin
# with the double-precision interval against the MPFR one, and a plain-double point
# evaluation, all in the same run. Interval code: -frounding-math (doc 02 s2).
add_executable(tricert_bench_proof bench_proof.cc)
target_link_libraries(tricert_bench_proof PRIVATE tricert_verify benchmark::benchmark)
target_compile_definitions(tricert_bench_proof PRIVATE TRICERT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(tricert_bench_proof PRIVATE -frounding-math)
set_target_properties(tricert_bench_proof PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The attainable moment set (doc 02 s4): hull build time, margin queries per second, and the
# check of whole flights per sample (issue 10).
add_executable(tricert_bench_attainability bench_attainability.cc)
target_link_libraries(tricert_bench_attainability PRIVATE tricert_verify benchmark::benchmark)
target_compile_definitions(tricert_bench_attainability PRIVATE TRICERT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(tricert_bench_attainability PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# A checked flight against its nominal flight (issue 10): sim::Simulate vs verify::CheckFlight
# with every check, without the attainability check, and with the budget's reruns one after
# another, for paper_case1, paper_case2 and paper_case1_full_hover; the ratios at the end.
add_executable(tricert_bench_checked_flight bench_checked_flight.cc)
target_link_libraries(tricert_bench_checked_flight PRIVATE tricert_verify benchmark::benchmark)
target_compile_definitions(tricert_bench_checked_flight PRIVATE TRICERT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(tricert_bench_checked_flight PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Campaign throughput (issue 12): runs per second of the shipped Case 2 campaign on 1 and 2
# threads and their ratio.
add_executable(tricert_bench_montecarlo bench_montecarlo.cc)
target_link_libraries(tricert_bench_montecarlo PRIVATE tricert_montecarlo benchmark::benchmark)
target_compile_definitions(tricert_bench_montecarlo PRIVATE TRICERT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(tricert_bench_montecarlo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# tricert firmware-check end to end on paper_case1 (issue 13): wall time, and instructions
# per controller step of the -O2 and -Os float32 builds, flash and RAM, as counters.
add_executable(tricert_bench_firmware bench_firmware_check.cc)
target_link_libraries(tricert_bench_firmware PRIVATE tricert_firmware_check benchmark::benchmark)
target_compile_definitions(tricert_bench_firmware PRIVATE TRICERT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(tricert_bench_firmware PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The gain tuner (issue 15): evaluations per second of the roll tuning objective of
# paper_case1 (a batch of 30 through the optimiser's Evaluator) on 1 and 2 threads, and the
# wall time of a 3,000-evaluation roll tuning; the ratios at the end.
add_executable(tricert_bench_tuning bench_tuning.cc)
target_link_libraries(tricert_bench_tuning PRIVATE tricert_tuning benchmark::benchmark)
target_compile_definitions(tricert_bench_tuning PRIVATE TRICERT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(tricert_bench_tuning PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
