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
