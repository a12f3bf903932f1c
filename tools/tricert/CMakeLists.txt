# The command line as a library (parsing apart from execution, for the fuzz target) and the
# program that calls it.
add_library(tricert_cli cli.cc report_job.cc optbench_job.cc tune_job.cc)
target_link_libraries(tricert_cli PUBLIC tricert_reports tricert_numerics_writer tricert_montecarlo tricert_verify
  tricert_firmware_check tricert_optbench_writer tricert_tune_writer PRIVATE CLI11::CLI11)
add_executable(tricert main.cc)
target_link_libraries(tricert PRIVATE tricert_cli)
# The binary lands at the top of the build tree: build/tricert.
set_target_properties(tricert PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
