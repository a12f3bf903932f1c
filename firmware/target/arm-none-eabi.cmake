# Toolchain file of the Cortex-M7 firmware build (doc 05, "The real firmware build"):
# Debian's gcc-arm-none-eabi 12.2 for the STM32F765's core (Cortex-M7, double-precision
# FPU fpv5-d16, hard-float ABI, Thumb-2), newlib-nano with semihosting (rdimon) so that the
# harness reads and writes host files when it runs in qemu-system-arm -M mps2-an500.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# (the compiler checks link a program: no startup or linker script exists yet then)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(_tricert_cpu "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
# The step's rules on the target (doc 00): no exceptions, no RTTI, no guard variables for
# function-local statics (single-threaded, and they would pull in __cxa_guard_*); every
# function and object in its own section so --gc-sections keeps only what is reached; one
# .su file per object for the stack depth.
set(_tricert_common "${_tricert_cpu} -ffunction-sections -fdata-sections -fstack-usage")
set(CMAKE_C_FLAGS_INIT "${_tricert_common}")
set(CMAKE_CXX_FLAGS_INIT "${_tricert_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${_tricert_cpu}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_tricert_cpu} --specs=nano.specs --specs=rdimon.specs -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
