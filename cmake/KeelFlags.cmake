# Project-wide compile flags, as INTERFACE targets so each part opts in explicitly.
#
# keel_deterministic: the floating-point contract that makes controller output bitwise
#   identical across x86-64, aarch64 and Cortex-M7 (see ../shared/NOTES.md):
#   -ffp-contract=off   no fused multiply-add (GCC fuses by default on ARM)
#   EIGEN_DONT_VECTORIZE  Eigen's explicit SIMD reorders reductions; scalar code does not.
#   GCC's auto-vectoriser never reorders FP reductions without -ffast-math, so -O3 is safe.
#   Keel's one explicit SIMD code, keel::math::sinCosArray (GCC vector extensions), is lane-wise
#   (no reduction across lanes): bitwise the scalar results (host_tests/math).
# keel_warnings: warnings as errors for codegen/, firmware_lib/ and generated/.
include_guard(GLOBAL)

option(KEEL_DETERMINISTIC "Bitwise-reproducible floating point across targets" ON)

if(NOT TARGET keel_deterministic)
  add_library(keel_deterministic INTERFACE)
  add_library(keel::deterministic ALIAS keel_deterministic)
  if(KEEL_DETERMINISTIC)
    target_compile_options(keel_deterministic INTERFACE
      $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>
      $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-ffp-contract=off>)
    target_compile_definitions(keel_deterministic INTERFACE EIGEN_DONT_VECTORIZE)
  endif()

  add_library(keel_warnings INTERFACE)
  add_library(keel::warnings ALIAS keel_warnings)
  target_compile_options(keel_warnings INTERFACE
    $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Werror -Wno-error=deprecated-declarations>)

  # Firmware code: no exceptions, no RTTI (enforced for firmware_lib/ and generated/).
  add_library(keel_firmware_flags INTERFACE)
  add_library(keel::firmware_flags ALIAS keel_firmware_flags)
  target_compile_options(keel_firmware_flags INTERFACE
    $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-exceptions -fno-rtti>)
  target_link_libraries(keel_firmware_flags INTERFACE keel_deterministic keel_warnings)
endif()

# C++17 template template argument matching (P0522R0): GCC applies it by default, clang 14 only
# with this flag. Keel's controllers take the QP solver as `template <typename, int, int, int>
# class SolverT`, and keel::qp::Solver has a fifth, defaulted parameter (the iteration capacity).
# Clang builds: the sanitizer build (KEEL_SANITIZE) and the fuzzers (KEEL_FUZZ).
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-frelaxed-template-template-args>)
endif()
