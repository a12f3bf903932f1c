configure_file(version.h.in ${CMAKE_BINARY_DIR}/generated/reports/version.h @ONLY)
add_library(tricert_reports run_writer.cc)
target_include_directories(tricert_reports PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tricert_reports PUBLIC tricert_verify nlohmann_json::nlohmann_json
                      PRIVATE Boost::headers)
