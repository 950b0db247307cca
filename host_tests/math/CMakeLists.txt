# Deterministic math kernels of firmware_lib/include/keel/math (Simbody-free: also built for
# cross targets, where the same bit patterns are checked by host_tests/firmware/ keel-replay-smoke).
keel_add_gtest(keel_sincos_test SOURCES sincos_test.cpp LIBS keel::firmware keel::deterministic LABELS unit)
keel_add_gtest(keel_atan2_exp_test SOURCES atan2_exp_test.cpp LIBS keel::firmware keel::deterministic LABELS unit)
