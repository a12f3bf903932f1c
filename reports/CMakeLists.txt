configure_file(version.h.in ${CMAKE_BINARY_DIR}/generated/reports/version.h @ONLY)
add_custom_target(tricert_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/reports/git_revision.h
          -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/reports/git_revision.h
  COMMENT "git revision for provenance")
# reports/: serialisation only (CSV, result/verdict/proof/compare/run JSON, console text,
# the report document's renderers: HTML, JUnit, gnuplot plots;
# provenance); every value comes from the typed results of verify/.
add_library(tricert_reports run_writer.cc verdict.cc compare_writer.cc proof_writer.cc certificate_writer.cc console.cc campaign_writer.cc
            report_config.cc report_document.cc gnuplot.cc plots.cc html_report.cc junit_writer.cc)
add_dependencies(tricert_reports tricert_git_revision)
target_include_directories(tricert_reports PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tricert_reports PUBLIC tricert_verify tricert_montecarlo nlohmann_json::nlohmann_json
                      PRIVATE Boost::headers Eigen3::Eigen PkgConfig::TricertMpfr)
# `tricert numerics`'s files (firmware/numerics.h), apart so that tricert_reports does not
# pull in the analysis scalars.
add_library(tricert_numerics_writer numerics_writer.cc)
target_link_libraries(tricert_numerics_writer PUBLIC tricert_numerics nlohmann_json::nlohmann_json)
# `tricert optbench`'s files (optimize/optbench.h), apart so that tricert_reports does not
# pull in the optimiser benchmark and pagmo2's peers.
add_library(tricert_optbench_writer optbench_writer.cc)
target_link_libraries(tricert_optbench_writer PUBLIC tricert_optimize nlohmann_json::nlohmann_json PRIVATE tricert_reports)
# `tricert tune`'s files (optimize/tuning.h), apart so that tricert_reports does not pull in
# the tuner.
add_library(tricert_tune_writer tune_writer.cc)
target_link_libraries(tricert_tune_writer PUBLIC tricert_tuning tricert_reports nlohmann_json::nlohmann_json)
