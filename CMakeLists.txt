# Keel — offline URDF→C++ dynamics generator and embedded whole-body controller.
#
#   codegen/       keel-codegen (host only, urdfdom)
#   generated/     committed generated dynamics for the G1 and the TRON1
#   firmware_lib/  the controller runtime: QP solver, WBC, loop (no heap, no exceptions)
#   host_tests/    GoogleTest + Simbody reference + benchmarks (host; the Simbody-free part also
#                  builds for cross targets, see KEEL_BUILD_TARGET_TESTS)
#   host_tests/firmware/  firmware replay images for host, aarch64 and Cortex-M7; no-heap proof
cmake_minimum_required(VERSION 3.22)
project(keel VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Where the upstream URDFs live. They are never copied into the project.
set(KEEL_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/models" CACHE PATH
    "Folder holding g1_29dof.urdf and pointfoot_PF_TRON1A.urdf")
set(KEEL_QP_FIXTURES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/qp" CACHE PATH
    "Folder holding the WBC QP fixtures (tests and keel-qp-bench)")
get_filename_component(KEEL_MODELS_DIR "${KEEL_MODELS_DIR}" ABSOLUTE)
get_filename_component(KEEL_QP_FIXTURES_DIR "${KEEL_QP_FIXTURES_DIR}" ABSOLUTE)

option(KEEL_BUILD_CODEGEN "Build keel-codegen (needs urdfdom; host only)" ON)
option(KEEL_BUILD_TESTS "Build host tests and benchmarks (needs Simbody, GoogleTest, Google Benchmark)" ON)
# Cross builds (cmake/toolchains/*.cmake): the toolchain files turn KEEL_BUILD_TESTS and
# KEEL_BUILD_CODEGEN off and set the options below. See README "Cross-compiling for robot firmware".
option(KEEL_BUILD_TARGET_TESTS
  "Build the Simbody-free host_tests for a cross target (GoogleTest from source, run under CMAKE_CROSSCOMPILING_EMULATOR)" OFF)
option(KEEL_BUILD_FIRMWARE "Build the firmware replay images and their checks (host_tests/firmware/)" ON)
option(KEEL_FIRMWARE_COMPARE_WITH_HOST "Cross builds: build the host reference of the images and compare bitwise" ON)
set(KEEL_TARGET_PLATFORM host CACHE STRING "Platform port of firmware images: host, linux (cross), cortex_m7")
set(KEEL_HOST_C_COMPILER cc CACHE STRING "Host C compiler for the host reference of a cross build")
set(KEEL_HOST_CXX_COMPILER c++ CACHE STRING "Host C++ compiler for the host reference of a cross build")
set(KEEL_HOST_REFERENCE_JOBS "" CACHE STRING "Parallel jobs for the host reference sub-build (empty: default)")

include(KeelFlags)

# Sanitizer build (issue 8): ASan + UBSan on every target, errors fatal. The allocation-counting
# tests are reported SKIPPED there (their malloc replacement conflicts with ASan's allocator;
# KEEL_REQUIRE_ALLOC_COUNTER in host_tests/common/alloc_counter.hpp). `./keel test` builds it in
# build-asan/ with clang (host_tests/fuzz/README.md "Sanitizers": GCC 12's ASan needs ~5x the
# compile time on the generated straight-line dynamics).
# Two UBSan checks are left out, for compile time only: object-size and pointer-overflow put a
# check on every Eigen element access; with them the generated G1 dynamics took 197 s to compile
# (clang 14), without them 41 s. ASan reports every out-of-bounds access itself (stack, heap and
# globals, more precisely than object-size); pointer-overflow (address arithmetic wrapping) is
# the one class no longer checked.
option(KEEL_SANITIZE "Build everything with -fsanitize=address,undefined (test builds only)" OFF)
if(KEEL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=object-size,pointer-overflow
                      -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
  # -O1 instead of the Release -O3 (2026-12-17, 2-core Xeon VM): the largest translation unit
  # (instantiate_g1_selectable.cpp) compiles in 59 s instead of 77 s, the whole tree from scratch
  # in 7.1 min (875 s of compile CPU), its 383 tests take 6.0 min; its controller computes bitwise
  # the same torques as the GCC -O3 build (keel_timing_torque_hash_vs_host, `./keel test`).
  foreach(lang C CXX)
    string(REGEX REPLACE "-O[0-9s]" "-O1" CMAKE_${lang}_FLAGS_RELEASE "${CMAKE_${lang}_FLAGS_RELEASE}")
  endforeach()
endif()

if(KEEL_EIGEN3_HOST_DIR)  # set by the cross toolchain files: Eigen is header-only, use the host's
  find_package(Eigen3 3.4 CONFIG REQUIRED PATHS ${KEEL_EIGEN3_HOST_DIR} NO_CMAKE_FIND_ROOT_PATH)
else()
  find_package(Eigen3 3.4 CONFIG REQUIRED)
endif()

include(KeelRobot)  # keel_add_robot and KEEL_ARCH_FLAGS (used by firmware_lib's keel_qp too)
add_subdirectory(firmware_lib)
if(KEEL_BUILD_CODEGEN)
  add_subdirectory(codegen)
endif()
add_subdirectory(generated)
include(KeelInstall)
if(KEEL_BUILD_TESTS OR KEEL_BUILD_TARGET_TESTS)
  enable_testing()
  add_subdirectory(host_tests)
endif()
# The sanitizer tree leaves the benchmarks and instruction-count tools out of `all`: no test runs
# them there, and instrumented timings and counts are not the product's (~27 s of compile CPU).
# `cmake --build build-asan --target <name>` still builds one.
if(KEEL_SANITIZE)
  foreach(tool keel_qp_gbench keel_dynamics_bench keel_dynamics_count keel_loop_bench keel_wbc_tick_timing
               keel_g1_tick_count)
    if(TARGET ${tool})
      set_target_properties(${tool} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    endif()
  endforeach()
endif()
option(KEEL_FUZZ "Build the libFuzzer targets (clang; host_tests/fuzz/README.md)" OFF)
set(KEEL_FUZZ_REPLAY_DIR "" CACHE PATH "Build + parity-test the generator inputs a fuzz run accepted")
if(KEEL_FUZZ OR KEEL_FUZZ_REPLAY_DIR)
  enable_testing()
  add_subdirectory(host_tests/fuzz)
endif()
if(KEEL_BUILD_FIRMWARE)
  enable_testing()
  add_subdirectory(host_tests/firmware firmware)  # binary dir stays build/firmware
endif()

# keel_uninstrumented_tests: what the tests that need an uninstrumented build run (CTest labels
# timing, budget, determinism, firmware, no_heap and alloc: wall-clock and instruction-count
# budgets, the torque hash the cross builds compare with, the firmware images, and the
# allocation-counting tests, which the sanitizer build skips). `./keel test` builds only this in
# build/ and runs only those labels there; every other test runs in the sanitizer build
# (build-asan/), whose controller output is bitwise the same (keel_timing_torque_hash_vs_host).
if(KEEL_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  function(keel_directory_targets out dir)
    get_property(all DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    set(t)
    foreach(target IN LISTS all)  # not the ones `all` leaves out (the link-must-fail negatives)
      get_target_property(excluded ${target} EXCLUDE_FROM_ALL)
      if(NOT excluded)
        list(APPEND t ${target})
      endif()
    endforeach()
    get_property(subs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    foreach(sub IN LISTS subs)
      keel_directory_targets(st ${sub})
      list(APPEND t ${st})
    endforeach()
    set(${out} ${t} PARENT_SCOPE)
  endfunction()
  get_property(alloc_tests GLOBAL PROPERTY KEEL_ALLOC_TEST_TARGETS)
  set(uninstrumented ${alloc_tests})
  set(dirs host_tests/timing)
  if(KEEL_BUILD_FIRMWARE)
    list(APPEND dirs host_tests/firmware)
  endif()
  foreach(dir IN LISTS dirs)
    keel_directory_targets(t ${PROJECT_SOURCE_DIR}/${dir})
    list(APPEND uninstrumented ${t})
  endforeach()
  if(TARGET keel-sim)
    list(APPEND uninstrumented keel-sim)  # keel_timing_record: the two-core run's recording
  endif()
  add_custom_target(keel_uninstrumented_tests)
  if(uninstrumented)
    add_dependencies(keel_uninstrumented_tests ${uninstrumented})
  endif()
endif()
