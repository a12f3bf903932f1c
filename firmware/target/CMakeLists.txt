# The Cortex-M7 firmware build (doc 05, issue 13), a project of its own configured with
# arm-none-eabi.cmake (firmware/CMakeLists.txt runs it as an ExternalProject of the host
# build when the cross tools are found). One ELF per build variant:
#   harness_{O2,Os}_contract_{off,fast}.elf   the harness of firmware-check
#   harness_fault.elf                         -O2, contraction off, a planted UsageFault
# Each ELF gets ELF.su beside it: the -fstack-usage lines of all its objects.
cmake_minimum_required(VERSION 3.20)
project(tricert_firmware_target CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Linked by the C driver: g++ would add -lstdc++_nano, which Debian ships only in the 1.5 GB
# libstdc++-arm-none-eabi-newlib (doc 05); the step needs no libstdc++ or libsupc++ code (no
# exceptions, RTTI, new or guard variables), only libc and libm. A symbol from libstdc++
# would fail this link.
set(CMAKE_CXX_LINK_EXECUTABLE
    "arm-none-eabi-gcc <FLAGS> <CMAKE_CXX_LINK_FLAGS> <LINK_FLAGS> <OBJECTS> -o <TARGET> <LINK_LIBRARIES> -lm")

get_filename_component(TRICERT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
# The controller's step sources (controller/CMakeLists.txt's step list without the
# transition manager and controller, which the flight step does not call); not gains.cc or
# transition_config.cc (the host-side validation): the link needs nothing from them.
set(_step_sources
  ${TRICERT_ROOT}/controller/blf_channel.cc
  ${TRICERT_ROOT}/controller/blf_controller.cc
  ${TRICERT_ROOT}/controller/pid_controller.cc
  ${TRICERT_ROOT}/controller/allocation.cc)
set(_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)

# tricert_firmware_variant(NAME OPT CONTRACT [FAULT]): one harness ELF.
function(tricert_firmware_variant name opt contract)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/startup.cc ${CMAKE_CURRENT_SOURCE_DIR}/harness.cc ${_step_sources})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_include_directories(${name} PRIVATE ${TRICERT_ROOT})
  # The flight list only (TRICERT_EXTENDED_SCALARS undefined): float and double.
  target_compile_options(${name} PRIVATE ${opt} -ffp-contract=${contract} -Wall -Wextra -Wdouble-promotion)
  if(ARGC GREATER 3)
    target_compile_definitions(${name} PRIVATE TRICERT_PLANT_FAULT=${ARGV3})
  endif()
  target_link_options(${name} PRIVATE -T${_linker_script} -Wl,-Map=$<TARGET_FILE:${name}>.map
    -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=_malloc_r,--wrap=_calloc_r,--wrap=_realloc_r)
  set_target_properties(${name} PROPERTIES LINK_DEPENDS ${_linker_script})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DOUT=$<TARGET_FILE:${name}>.su "-DOBJECTS=$<TARGET_OBJECTS:${name}>"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/collect_stack_usage.cmake
    VERBATIM)
endfunction()

tricert_firmware_variant(harness_O2_contract_off -O2 off)
tricert_firmware_variant(harness_O2_contract_fast -O2 fast)
tricert_firmware_variant(harness_Os_contract_off -Os off)
tricert_firmware_variant(harness_Os_contract_fast -Os fast)
tricert_firmware_variant(harness_fault -O2 off 1)
