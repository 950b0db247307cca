# Toolchain: aarch64 Linux (Debian g++-aarch64-linux-gnu), tests run under qemu-aarch64.
#
#   cmake -S . -B build-aarch64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
#   cmake --build build-aarch64 && ctest --test-dir build-aarch64
#
# binfmt_misc is not mounted on CI machines, so CTest names the emulator explicitly;
# -L points the emulator's dynamic loader at the target sysroot.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(KEEL_CROSS_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER   ${KEEL_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${KEEL_CROSS_TRIPLE}-g++)
set(KEEL_AARCH64_SYSROOT /usr/${KEEL_CROSS_TRIPLE})

# Same section garbage collection as the Cortex-M7 build, so image sizes are comparable.
set(CMAKE_C_FLAGS_INIT "-ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "-ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")

set(CMAKE_CROSSCOMPILING_EMULATOR "qemu-aarch64;-L;${KEEL_AARCH64_SYSROOT}")

# Libraries and headers come from the target tree only; programs (nm, qemu) from the host.
set(CMAKE_FIND_ROOT_PATH ${KEEL_AARCH64_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Eigen is header-only and architecture-independent: use the host's config
# (the top-level find_package(Eigen3) adds PATHS/NO_CMAKE_FIND_ROOT_PATH when this is set).
set(KEEL_EIGEN3_HOST_DIR /usr/share/eigen3/cmake)
# GoogleTest is compiled for the target from the Debian source package.
set(KEEL_GTEST_SOURCE_DIR /usr/src/googletest)
# Simbody, urdfdom and Google Benchmark have no aarch64 build here: no codegen, no Simbody tests.
set(KEEL_BUILD_CODEGEN OFF CACHE BOOL "" FORCE)
set(KEEL_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(KEEL_BUILD_TARGET_TESTS ON CACHE BOOL "" FORCE)
set(KEEL_TARGET_PLATFORM linux CACHE STRING "" FORCE)
