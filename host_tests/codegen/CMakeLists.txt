# Tests of keel-codegen and of the committed generated dynamics.
keel_add_gtest(keel_codegen_dynamics_test
  SOURCES dynamics_consistency_test.cpp
  LIBS keel::g1 keel::tron1
  LABELS codegen)
