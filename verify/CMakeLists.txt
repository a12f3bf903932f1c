# MPFR: correctly rounded transcendental bounds of the interval proof (doc 02 s2).
find_package(PkgConfig REQUIRED)
# (prefix TricertMpfr, not MPFR: CGAL's FindMPFR reads MPFR_LIBRARIES as a single path)
pkg_check_modules(TricertMpfr REQUIRED IMPORTED_TARGET GLOBAL mpfr)
add_library(tricert_verify lyapunov.cc envelope.cc budget.cc certificate.cc scenario.cc host_plant.cc closed_loop.cc integrators.cc simulate.cc metrics.cc compare.cc interval_proof.cc
            transition_report.cc)
target_link_libraries(tricert_verify PUBLIC tricert_interval tricert_controller tricert_model tricert_common nlohmann_json::nlohmann_json
                      PRIVATE SUNDIALS::cvode SUNDIALS::arkode PkgConfig::TricertMpfr)
# Directed rounding must not be optimised away in the interval code (doc 02 s2).
set_source_files_properties(interval_proof.cc PROPERTIES COMPILE_OPTIONS -frounding-math)

# The attainable moment set (doc 02 s4) is the only CGAL code: its own small library, so that
# CGAL's -frounding-math and compile cost (~20 s, ~1 GB per hull TU, doc 07) stay in one file.
add_library(tricert_attainability attainability.cc flight_attainability.cc)
target_link_libraries(tricert_attainability PUBLIC tricert_verify tricert_controller tricert_model tricert_common
                      PRIVATE CGAL::CGAL)
