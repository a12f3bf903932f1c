add_library(tricert_common config_reader.cc validate.cc rng.cc atomic_file.cc output_folder.cc interrupt.cc)
target_link_libraries(tricert_common PRIVATE tomlplusplus::tomlplusplus)
