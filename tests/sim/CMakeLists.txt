# GoogleTest suites of sim/ (doc 00: one test file per source file).
tricert_add_test(sim_simulate_test SOURCES simulate_test.cc LIBS tricert_verify tricert_reports)
tricert_add_test(sim_scenario_test SOURCES scenario_test.cc LIBS tricert_sim)
tricert_add_test(sim_integrators_test SOURCES integrators_test.cc LIBS tricert_sim)
tricert_add_test(sim_host_plant_test SOURCES host_plant_test.cc LIBS tricert_sim)
tricert_add_test(sim_stiffness_test SOURCES stiffness_test.cc LIBS tricert_sim)
tricert_add_test(sim_closed_loop_test SOURCES closed_loop_test.cc LIBS tricert_sim)
tricert_add_test(sim_hover_linearization_test SOURCES hover_linearization_test.cc LIBS tricert_sim Eigen3::Eigen)
tricert_add_test(sim_turbulence_test SOURCES turbulence_test.cc LIBS tricert_sim)
