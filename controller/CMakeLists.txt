# The controller is the code that flies: float-clean (doc 00).
add_library(tricert_controller blf_channel.cc blf_controller.cc gains.cc)
target_link_libraries(tricert_controller PUBLIC tricert_model tricert_common)
target_compile_options(tricert_controller PRIVATE -Wdouble-promotion -Wfloat-equal -Wconversion)
