# MPFR: correctly rounded transcendental bounds of the interval proof (doc 02 s2).
find_package(PkgConfig REQUIRED)
# (prefix TricertMpfr, not MPFR: CGAL's FindMPFR reads MPFR_LIBRARIES as a single path)
pkg_check_modules(TricertMpfr REQUIRED IMPORTED_TARGET GLOBAL mpfr)

# The attainable moment set (doc 02 s4) is the only CGAL code: its own small library, so that
# CGAL's -frounding-math and compile cost (~20 s, ~1 GB per hull TU, doc 07) stay in one file.
add_library(tricert_attainability attainability.cc)
target_link_libraries(tricert_attainability PUBLIC tricert_controller tricert_model tricert_common
                      PRIVATE CGAL::CGAL)

# verify/: the verdict, the barrier monitor, the requirements, Lyapunov envelopes, interval
# proofs and certificates, the error budget, metrics, comparison, and CheckFlight.
add_library(tricert_verify verdict.cc barrier.cc lyapunov.cc envelope.cc budget.cc certificate.cc metrics.cc
            compare.cc interval_proof.cc peak_gain.cc attack.cc flight_attainability.cc check_flight.cc prove.cc
            cascade_certificate.cc)
target_link_libraries(tricert_verify PUBLIC tricert_sim tricert_attainability tricert_interval tricert_controller tricert_model
                      tricert_common
                      PRIVATE PkgConfig::TricertMpfr Eigen3::Eigen)
# Directed rounding must not be optimised away in the interval code (doc 02 s2).
set_source_files_properties(interval_proof.cc PROPERTIES COMPILE_OPTIONS -frounding-math)
# The peak-gain bound (issue 16): its L1 norms and contraction run in the upward mode.
set_source_files_properties(peak_gain.cc PROPERTIES COMPILE_OPTIONS -frounding-math)
# The cascade certificate's coupling bounds run on the MPFR-rounded Interval.
set_source_files_properties(cascade_certificate.cc PROPERTIES COMPILE_OPTIONS -frounding-math)
