add_library(tricert_verify lyapunov.cc scenario.cc host_plant.cc closed_loop.cc integrators.cc simulate.cc metrics.cc compare.cc)
target_link_libraries(tricert_verify PUBLIC tricert_controller tricert_model tricert_common nlohmann_json::nlohmann_json
                      PRIVATE SUNDIALS::cvode SUNDIALS::arkode)
