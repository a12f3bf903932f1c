# firmware/ (doc 00, doc 05): the number types of the chip (header-only: fixed_point.h,
# float32_enclosure.h, named by common/scalars.h's analysis list), the step as it flies
# (flight_step.h, shared by the host emulation, the analysis and the Cortex-M7 harness),
# the host-side numerics analysis (its own target), and the Cortex-M7 cross build run in
# QEMU (target/, built with its own toolchain file when the cross tools are found).

# The step compiled as the firmware compiles it, on the flight list only: an exception,
# RTTI or host-only header that creeps into it breaks the build here.
add_library(tricert_firmware_freestanding_check OBJECT freestanding_check.cc)
target_compile_options(tricert_firmware_freestanding_check PRIVATE
  -fno-exceptions -fno-rtti -Wdouble-promotion -Wfloat-equal -Wconversion -Werror)

# Debian's libfixmath (Q16.16, libfixmath-dev; doc 05: the reference fixed-point library):
# only the cross-check of tests/firmware/fixed_point_test.cc links it; fixed_point.h and the
# analysis do not need it.
find_path(TRICERT_LIBFIXMATH_INCLUDE_DIR fix16.h PATH_SUFFIXES libfixmath)
find_library(TRICERT_LIBFIXMATH_LIBRARY NAMES libfixmath)
if(TRICERT_LIBFIXMATH_INCLUDE_DIR AND TRICERT_LIBFIXMATH_LIBRARY)
  add_library(TricertLibfixmath INTERFACE)
  target_include_directories(TricertLibfixmath SYSTEM INTERFACE ${TRICERT_LIBFIXMATH_INCLUDE_DIR})
  target_link_libraries(TricertLibfixmath INTERFACE ${TRICERT_LIBFIXMATH_LIBRARY})
  target_compile_definitions(TricertLibfixmath INTERFACE TRICERT_HAVE_LIBFIXMATH=1)
  message(STATUS "libfixmath: ${TRICERT_LIBFIXMATH_LIBRARY} (the fixed-point cross-check)")
else()
  message(STATUS "libfixmath not found (apt-get install libfixmath-dev): the fixed-point "
                 "cross-check against it is not built")
endif()
