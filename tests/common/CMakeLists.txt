# GoogleTest suites of common/ (doc 00: one test file per source file).
tricert_add_test(common_rng_test SOURCES rng_test.cc LIBS tricert_common)
tricert_add_test(common_config_reader_test SOURCES config_reader_test.cc LIBS tricert_common GTest::gmock)
tricert_add_test(common_atomic_file_test SOURCES atomic_file_test.cc LIBS tricert_common)
tricert_add_test(common_output_folder_test SOURCES output_folder_test.cc LIBS tricert_common)
tricert_add_test(common_validate_test SOURCES validate_test.cc LIBS tricert_common)
# The scalar helpers and the interval type over the extended list (interval, MPFR).
tricert_add_test(common_scalars_test SOURCES scalars_test.cc LIBS tricert_common tricert_extended_scalars)
tricert_add_test(common_interval_test SOURCES interval_test.cc LIBS tricert_interval PkgConfig::TricertMpfr)
set_source_files_properties(interval_test.cc PROPERTIES COMPILE_OPTIONS -frounding-math)
# The upward-rounded interval of the decay proof and its double cos/sin, against MPFR.
tricert_add_test(common_upward_interval_test SOURCES upward_interval_test.cc
                 LIBS tricert_interval PkgConfig::TricertMpfr PkgConfig::TricertGmp)
set_source_files_properties(upward_interval_test.cc PROPERTIES COMPILE_OPTIONS -frounding-math)
# RunAll and the persistent thread pool (the optimisers' batches, issue 15).
tricert_add_test(common_parallel_test SOURCES parallel_test.cc LIBS tricert_common)
