# Monte-Carlo campaigns (doc 04, issue 12): campaign files and dispersions, the runner
# (threads, resume, MPI ranks), the statistics, falsification (pagmo2 CMA-ES).
add_library(tricert_montecarlo campaign.cc run_record.cc runner.cc statistics.cc distributed.cc falsify.cc recheck.cc)
target_link_libraries(tricert_montecarlo PUBLIC tricert_verify PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                      Boost::headers Pagmo::pagmo Eigen3::Eigen)
if(TRICERT_MPI)
  target_link_libraries(tricert_montecarlo PRIVATE MPI::MPI_CXX)
  target_compile_definitions(tricert_montecarlo PRIVATE TRICERT_HAVE_MPI=1)
endif()
