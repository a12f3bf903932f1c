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

# The host-side numerics analysis (issue 13): the one recorder of the step's inputs, and
# the open- and closed-loop analysis of the step on the chip's scalars against MPFR and
# double (FlightStep<Mpfr> needs the analysis scalar list: tricert_extended_scalars, with
# its -frounding-math).
add_library(tricert_numerics record_inputs.cc numerics.cc)
target_link_libraries(tricert_numerics PUBLIC tricert_sim tricert_controller tricert_verify tricert_extended_scalars
                      tricert_common)
