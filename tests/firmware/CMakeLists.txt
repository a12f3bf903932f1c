# The firmware's host side (unit) and the Cortex-M7 build run in QEMU (e2e: Release only;
# they skip themselves when the cross tools were not found at configure time).
tricert_add_test(firmware_check_unit_test SOURCES firmware_check_unit_test.cc LIBS tricert_firmware_check)
tricert_add_test(firmware_qemu_test SOURCES firmware_qemu_test.cc LIBS tricert_firmware_check LABELS e2e)

# GoogleTest suites of firmware/ (doc 00: one test file per source file).
# The Q format against MPFR, and against Debian's libfixmath when it is found
# (firmware/CMakeLists.txt; tools/setup-debian.sh installs libfixmath-dev).
set(_fx_libs tricert_common tricert_extended_scalars)
if(TARGET TricertLibfixmath)
  list(APPEND _fx_libs TricertLibfixmath)
endif()
tricert_add_test(firmware_fixed_point_test SOURCES fixed_point_test.cc LIBS ${_fx_libs})

# GoogleTest suites of firmware/ (doc 05, issue 13): the number types of the chip and the
# numerics analysis (the extended scalar list: the analysis types).
tricert_add_test(firmware_float32_enclosure_test SOURCES float32_enclosure_test.cc
                 LIBS tricert_float32_bound tricert_controller tricert_interval tricert_extended_scalars)
# GCC 12.2 -O3's SLP vectorizer drops the double -> float -> double rounding of the test
# inputs here, as in tests/controller/blf_controller_test.cc (see tests/controller/
# CMakeLists.txt): measured, HoverInput's state came out unrounded (s16 = -0.0086235936807733757,
# not a float), so float and MPFR stepped from different inputs and the enclosure test failed.
# With -fno-tree-slp-vectorize the inputs are floats.
set_source_files_properties(float32_enclosure_test.cc PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)

# The firmware numerics analysis (firmware/numerics.h) and its recorder.
tricert_add_test(firmware_numerics_test SOURCES numerics_test.cc LIBS tricert_numerics)
# The barrier certificate for the firmware's arithmetic.
tricert_add_test(firmware_arithmetic_certificate_test SOURCES arithmetic_certificate_test.cc LIBS tricert_numerics)
