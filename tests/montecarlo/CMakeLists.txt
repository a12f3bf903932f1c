# Monte-Carlo campaigns (montecarlo/): small campaigns (tens of runs, short flights).
tricert_add_test(montecarlo_campaign_test SOURCES campaign_test.cc LIBS tricert_montecarlo Boost::headers)
tricert_add_test(montecarlo_statistics_test SOURCES statistics_test.cc LIBS tricert_montecarlo)
tricert_add_test(montecarlo_runner_test SOURCES runner_test.cc LIBS tricert_montecarlo tricert_reports)
tricert_add_test(montecarlo_recheck_test SOURCES recheck_test.cc LIBS tricert_montecarlo tricert_reports)
# The command line as a subprocess: a campaign killed (SIGKILL) and resumed, replay, falsify.
tricert_add_test(montecarlo_cli_test SOURCES cli_test.cc LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(montecarlo_cli_test tricert)
# mpirun -np 2 against the threaded run, byte for byte (only when built with MPI).
if(TRICERT_MPI)
  find_program(TRICERT_MPIRUN NAMES mpirun REQUIRED)
  tricert_add_test(montecarlo_mpi_test SOURCES mpi_test.cc LABELS e2e)
  target_compile_definitions(montecarlo_mpi_test PRIVATE TRICERT_MPIRUN="${TRICERT_MPIRUN}")
  add_dependencies(montecarlo_mpi_test tricert)
endif()
