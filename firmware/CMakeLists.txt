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

# The rigorous float32 error bound of the step over an input box (float32_bound.h: the step
# on firmware::Float32Enclosure, bisected where undecided). Host side; -frounding-math as
# common/CMakeLists.txt explains (the enclosure's interval arithmetic rounds outward).
if(TRICERT_EXTENDED_SCALARS)
  add_library(tricert_float32_bound float32_bound.cc)
  target_link_libraries(tricert_float32_bound PUBLIC tricert_controller tricert_interval
                        tricert_extended_scalars)
  target_compile_options(tricert_float32_bound PRIVATE -frounding-math)
endif()
