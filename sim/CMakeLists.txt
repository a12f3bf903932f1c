# sim/: scenarios and their validation, stimuli, the host plant, the closed loop, the
# SUNDIALS integrators and Simulate (samples and statistics; no verdicts: doc 00).
add_library(tricert_sim scenario.cc tune_config.cc host_plant.cc closed_loop.cc integrators.cc stiffness.cc simulate.cc transition_stats.cc turbulence.cc)
target_link_libraries(tricert_sim PUBLIC tricert_controller tricert_model tricert_common
                      PRIVATE SUNDIALS::cvode SUNDIALS::arkode Eigen3::Eigen)
