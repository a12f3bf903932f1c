add_executable(tricert main.cc)
target_link_libraries(tricert PRIVATE tricert_reports tricert_verify CLI11::CLI11)
# The binary lands at the top of the build tree: build/tricert.
set_target_properties(tricert PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
