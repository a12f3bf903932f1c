# The controller is the code that flies: float-clean, and its step compiles freestanding
# (doc 00: -fno-exceptions -fno-rtti, no heap, no host-only headers).
set(TRICERT_CONTROLLER_STEP_SOURCES blf_channel.cc blf_controller.cc pid_controller.cc allocation.cc
    transition_manager.cc transition_controller.cc)
add_library(tricert_controller ${TRICERT_CONTROLLER_STEP_SOURCES} gains.cc transition_config.cc)
target_link_libraries(tricert_controller PUBLIC tricert_model tricert_common)
target_compile_options(tricert_controller PRIVATE -Wdouble-promotion -Wfloat-equal -Wconversion)
# Test builds (TRICERT_EXTENDED_SCALARS): each .cc's instantiation macro adds the interval
# and MPFR types (common/scalars.h), compiled with -frounding-math (it changes no result in
# the default rounding mode, only forbids optimisations that assume it).
target_link_libraries(tricert_controller PRIVATE tricert_extended_scalars)

# The same step sources compiled as the firmware will compile them: any exception, RTTI or
# host-only dependency that creeps into the step breaks the build here, not on the target.
# (Without TRICERT_EXTENDED_SCALARS: the flight list only, no Boost or MPFR header.)
add_library(tricert_controller_freestanding_check OBJECT ${TRICERT_CONTROLLER_STEP_SOURCES})
target_compile_options(tricert_controller_freestanding_check PRIVATE
  -fno-exceptions -fno-rtti -Wdouble-promotion -Wfloat-equal -Wconversion -Werror)
