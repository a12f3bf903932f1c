add_library(tricert_verify lyapunov.cc scenario.cc closed_loop.cc integrators.cc simulate.cc)
target_link_libraries(tricert_verify PUBLIC tricert_controller tricert_model tricert_common
                      PRIVATE SUNDIALS::cvode SUNDIALS::arkode)
