# GoogleTest suites of firmware/ (doc 00: one test file per source file).
# The Q format against MPFR, and against Debian's libfixmath when it is found
# (firmware/CMakeLists.txt; tools/setup-debian.sh installs libfixmath-dev).
set(_fx_libs tricert_common tricert_extended_scalars)
if(TARGET TricertLibfixmath)
  list(APPEND _fx_libs TricertLibfixmath)
endif()
tricert_add_test(firmware_fixed_point_test SOURCES fixed_point_test.cc LIBS ${_fx_libs})
