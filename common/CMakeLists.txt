add_library(tricert_common config_reader.cc validate.cc rng.cc atomic_file.cc)
target_link_libraries(tricert_common PRIVATE tomlplusplus::tomlplusplus)
