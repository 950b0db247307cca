# Deterministic math kernels of firmware_lib/include/keel/math (Simbody-free: also built for
# cross targets, where the same bit patterns are checked by host_tests/firmware/ keel-replay-smoke).
keel_add_gtest(keel_sincos_test SOURCES sincos_test.cpp LIBS keel::firmware keel::deterministic LABELS unit)
keel_add_gtest(keel_atan2_exp_test SOURCES atan2_exp_test.cpp LIBS keel::firmware keel::deterministic LABELS unit)
# sinCosArray (the generated dynamics' joint sin/cos) bitwise against sinCos: with the project's
# flags and, on the host, with the generated dynamics' ISA flags (KEEL_ARCH_FLAGS: -mavx2).
keel_add_gtest(keel_sincos_array_test SOURCES sincos_array_test.cpp LIBS keel::firmware keel::deterministic LABELS unit)
if(NOT CMAKE_CROSSCOMPILING)
  keel_add_gtest(keel_sincos_array_test_arch SOURCES sincos_array_test.cpp LIBS keel::firmware keel::deterministic LABELS unit)
  keel_apply_dynamics_arch_flags(keel_sincos_array_test_arch)
endif()
