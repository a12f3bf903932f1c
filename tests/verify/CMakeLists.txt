# GoogleTest suites of verify/ (doc 00: one test file per source file).
tricert_add_test(verify_simulate_test SOURCES simulate_test.cc LIBS tricert_verify tricert_reports)
tricert_add_test(verify_scenario_test SOURCES scenario_test.cc LIBS tricert_verify)
tricert_add_test(verify_lyapunov_test SOURCES lyapunov_test.cc LIBS tricert_verify)
tricert_add_test(verify_integrators_test SOURCES integrators_test.cc LIBS tricert_verify)
tricert_add_test(verify_metrics_test SOURCES metrics_test.cc LIBS tricert_verify)
tricert_add_test(verify_compare_test SOURCES compare_test.cc LIBS tricert_verify)
tricert_add_test(verify_host_plant_test SOURCES host_plant_test.cc LIBS tricert_verify)
