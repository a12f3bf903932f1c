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

# ---- The Cortex-M7 build (target/, doc 05), when the cross tools are found -------------------
find_program(TRICERT_ARM_GXX arm-none-eabi-g++)
find_program(TRICERT_ARM_SIZE arm-none-eabi-size)
find_program(TRICERT_ARM_NM arm-none-eabi-nm)
find_program(TRICERT_QEMU_ARM qemu-system-arm)
set(TRICERT_FIRMWARE_DIR "")
if(NOT TRICERT_ARM_GXX)
  message(STATUS "firmware: arm-none-eabi-g++ not found: the Cortex-M7 build and its tests are skipped")
elseif(NOT TRICERT_QEMU_ARM)
  message(STATUS "firmware: qemu-system-arm not found: the Cortex-M7 build and its tests are skipped")
else()
  include(ExternalProject)
  set(TRICERT_FIRMWARE_DIR ${CMAKE_BINARY_DIR}/firmware/target)
  message(STATUS "firmware: the Cortex-M7 build (${TRICERT_ARM_GXX}) into ${TRICERT_FIRMWARE_DIR}, run with ${TRICERT_QEMU_ARM}")
  # Its own configure with the toolchain file; BUILD_ALWAYS so that its Ninja decides what
  # is out of date (a controller .cc or header edited rebuilds the ELFs on the next
  # `cmake --build build`); nothing to install.
  ExternalProject_Add(tricert_firmware_target
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/target
    BINARY_DIR ${TRICERT_FIRMWARE_DIR}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/target/arm-none-eabi.cmake -DCMAKE_BUILD_TYPE=
    CMAKE_GENERATOR ${CMAKE_GENERATOR}
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    USES_TERMINAL_BUILD ON)
endif()
set(TRICERT_FIRMWARE_DIR ${TRICERT_FIRMWARE_DIR} PARENT_SCOPE)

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
elseif(TRICERT_BUILD_TESTS)
  message(FATAL_ERROR "libfixmath not found: the fixed-point cross-check needs it "
                      "(apt-get install libfixmath-dev, or bash tools/setup-debian.sh)")
endif()

# The rigorous float32 error bound of the step over an input box (float32_bound.h: the step
# on firmware::Float32Enclosure, bisected where undecided). Host side; -frounding-math as
# common/CMakeLists.txt explains (the enclosure's interval arithmetic rounds outward).
add_library(tricert_float32_bound float32_bound.cc)
target_link_libraries(tricert_float32_bound PUBLIC tricert_controller tricert_interval tricert_extended_scalars)
target_compile_options(tricert_float32_bound PRIVATE -frounding-math)

# The host-side numerics analysis (issue 13): the one recorder of the step's inputs, and
# the open- and closed-loop analysis of the step on the chip's scalars against MPFR and
# double (FlightStep<Mpfr> needs the analysis scalar list: tricert_extended_scalars, with
# its -frounding-math).
add_library(tricert_numerics record_inputs.cc numerics.cc arithmetic_certificate.cc)
target_link_libraries(tricert_numerics PUBLIC tricert_sim tricert_controller tricert_verify tricert_extended_scalars
                      tricert_common tricert_float32_bound)

# `tricert firmware-check`: the inputs recorded from a scenario (record_inputs.h) and
# sampled near the envelope (numerics.h), the emulator runs and the comparison with the
# host float32 emulation; the ELF and tool paths baked in ("" when the cross build is
# skipped: the check then says not run).
add_library(tricert_firmware_check firmware_check.cc)
target_link_libraries(tricert_firmware_check PUBLIC tricert_numerics tricert_sim tricert_verify tricert_common
  tricert_controller PRIVATE nlohmann_json::nlohmann_json)
set(_qemu "")
set(_size "")
set(_nm "")
if(TRICERT_FIRMWARE_DIR)
  set(_qemu ${TRICERT_QEMU_ARM})
  set(_size ${TRICERT_ARM_SIZE})
  set(_nm ${TRICERT_ARM_NM})
  add_dependencies(tricert_firmware_check tricert_firmware_target)
endif()
target_compile_definitions(tricert_firmware_check PRIVATE
  TRICERT_FIRMWARE_DIR="${TRICERT_FIRMWARE_DIR}" TRICERT_QEMU="${_qemu}" TRICERT_ARM_SIZE="${_size}"
  TRICERT_ARM_NM="${_nm}")
