# Toolchain: bare-metal Arm Cortex-M7 with double-precision FPU (Debian gcc-arm-none-eabi + newlib),
# images run under `qemu-system-arm -M mps2-an500` with semihosting.
#
#   cmake -S . -B build-m7 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/cortex-m7.cmake
#   cmake --build build-m7 && ctest --test-dir build-m7
#   cmake -S . -B build-m7sp -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/cortex-m7.cmake -DKEEL_M7_FPU=sp
#
# Flags (see ../shared/NOTES.md, Cross-compilation):
#   -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard   M7 with the double-precision FPU
#       (multilib thumb/v7e-m+dp/hard); doubles are native, FP arguments in d0-d7.
#   -fno-exceptions -fno-rtti                no unwinder, no typeinfo
#   -fno-threadsafe-statics                  no __cxa_guard_* (single core, no RTOS)
#   -fno-use-cxa-atexit                      no __cxa_atexit/__dso_handle registration
#   -ffunction-sections -fdata-sections + --gc-sections: drop what the image does not reach.
#   --specs=nano.specs --specs=nosys.specs   newlib-nano (libc/libm only: memcpy, sqrt, sin...)
#
# C++ objects are linked with the C driver (arm-none-eabi-gcc), so neither libstdc++ nor libsupc++
# is on the link line: operator new, __cxa_* and typeinfo cannot be pulled in silently, and only
# the 1.2 MiB libstdc++-arm-none-eabi-dev headers are needed (not the 299 MiB
# libstdc++-arm-none-eabi-newlib libraries).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)   # no startup code for try_compile executables

set(CMAKE_C_COMPILER   arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)

# KEEL_M7_FPU: dp (default) = fpv5-d16, the M7 with the double-precision FPU (e.g. STM32H7);
# sp = fpv5-sp-d16, an M7 with only the single-precision FPU (e.g. STM32F7x6/F7x2): doubles
# become libgcc soft-float calls (__aeabi_dmul ...), and only the float controller images are
# built (KEEL_FIRMWARE_FLOAT_ONLY; multilib thumb/v7e-m+fp/hard).
set(KEEL_M7_FPU dp CACHE STRING "Cortex-M7 FPU: dp (fpv5-d16) or sp (fpv5-sp-d16)")
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES KEEL_M7_FPU)
if(KEEL_M7_FPU STREQUAL "sp")
  set(KEEL_M7_FPU_FLAG -mfpu=fpv5-sp-d16)
  set(KEEL_FIRMWARE_FLOAT_ONLY ON CACHE BOOL "" FORCE)
else()
  set(KEEL_M7_FPU_FLAG -mfpu=fpv5-d16)
endif()
set(KEEL_M7_ARCH_FLAGS "-mcpu=cortex-m7 -mthumb ${KEEL_M7_FPU_FLAG} -mfloat-abi=hard")
# -fstack-usage / -fcallgraph-info=su write <object>.su / .ci next to each object: the inputs of
# the worst-case stack report (cmake/scripts/firmware_report.cmake).
set(KEEL_M7_STACK_FLAGS "-fstack-usage -fcallgraph-info=su")
set(CMAKE_C_FLAGS_INIT   "${KEEL_M7_ARCH_FLAGS} ${KEEL_M7_STACK_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${KEEL_M7_ARCH_FLAGS} ${KEEL_M7_STACK_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${KEEL_M7_ARCH_FLAGS} --specs=nano.specs --specs=nosys.specs -nostartfiles -Wl,--gc-sections")
set(CMAKE_CXX_LINK_EXECUTABLE
    "<CMAKE_C_COMPILER> <FLAGS> <CMAKE_CXX_LINK_FLAGS> <LINK_FLAGS> <OBJECTS> -o <TARGET> <LINK_LIBRARIES> -lm")

set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

set(CMAKE_CROSSCOMPILING_EMULATOR
    "qemu-system-arm;-M;mps2-an500;-nographic;-monitor;none;-serial;none;-semihosting-config;enable=on,target=native;-icount;shift=6;-kernel")

set(KEEL_EIGEN3_HOST_DIR /usr/share/eigen3/cmake)
set(KEEL_BUILD_CODEGEN OFF CACHE BOOL "" FORCE)
set(KEEL_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(KEEL_BUILD_TARGET_TESTS OFF CACHE BOOL "" FORCE)   # no OS: GoogleTest does not run here
set(KEEL_TARGET_PLATFORM cortex_m7 CACHE STRING "" FORCE)
