# GoogleTest suites of verify/ (doc 00: one test file per source file).
tricert_add_test(verify_lyapunov_test SOURCES lyapunov_test.cc LIBS tricert_verify)
tricert_add_test(verify_envelope_test SOURCES envelope_test.cc LIBS tricert_verify)
tricert_add_test(verify_budget_test SOURCES budget_test.cc LIBS tricert_verify)
tricert_add_test(verify_certificate_test SOURCES certificate_test.cc LIBS tricert_verify)
tricert_add_test(verify_metrics_test SOURCES metrics_test.cc LIBS tricert_verify)
tricert_add_test(verify_compare_test SOURCES compare_test.cc LIBS tricert_verify)
tricert_add_test(verify_interval_proof_test SOURCES interval_proof_test.cc LIBS tricert_verify)
set_source_files_properties(interval_proof_test.cc PROPERTIES COMPILE_OPTIONS -frounding-math)
tricert_add_test(verify_attainability_test SOURCES attainability_test.cc LIBS tricert_verify GTest::gmock)
tricert_add_test(verify_flight_attainability_test SOURCES flight_attainability_test.cc LIBS tricert_verify)
tricert_add_test(verify_transition_test SOURCES transition_test.cc LIBS tricert_verify tricert_reports)
tricert_add_test(verify_back_transition_test SOURCES back_transition_test.cc LIBS tricert_verify tricert_reports)
tricert_add_test(verify_verdict_test SOURCES verdict_test.cc LIBS tricert_verify)
tricert_add_test(verify_check_flight_test SOURCES check_flight_test.cc LIBS tricert_verify tricert_reports)
# The peak-gain bound and its attack (issue 16 part 1); interval code: -frounding-math.
tricert_add_test(verify_peak_gain_test SOURCES peak_gain_test.cc LIBS tricert_verify PkgConfig::TricertMpfr PkgConfig::TricertGmp)
set_source_files_properties(peak_gain_test.cc PROPERTIES COMPILE_OPTIONS -frounding-math)
tricert_add_test(verify_attack_test SOURCES attack_test.cc LIBS tricert_verify tricert_reports)
# The cascade's small-gain certificate (issue 16 part 2).
tricert_add_test(verify_cascade_certificate_test SOURCES cascade_certificate_test.cc
                 LIBS tricert_verify tricert_reports PkgConfig::TricertMpfr PkgConfig::TricertGmp)
set_source_files_properties(cascade_certificate_test.cc PROPERTIES COMPILE_OPTIONS -frounding-math)
