add_library(tricert_model control_plant.cc aerodynamics.cc full_plant.cc trim.cc vehicle_validation.cc)
target_link_libraries(tricert_model PUBLIC tricert_common PRIVATE Eigen3::Eigen)
