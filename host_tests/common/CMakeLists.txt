keel_add_gtest(keel_alloc_counter_test SOURCES alloc_counter_test.cpp ALLOC_ONLY LABELS unit)

# keel_test_controllers: the G1 and TRON1 controllers the tests share, compiled once
# (controllers/controllers.hpp explains why), under the firmware flags and with -fstack-usage.
# Cross builds (KEEL_TARGET_TESTS_ONLY) build only the instance their tests use (the G1 weighted
# controller of the determinism and timing programs): the others would cost minutes of compile
# time there for nothing; a cross test that used one would fail to link, not silently recompile.
if(TARGET keel_g1 AND TARGET keel_tron1 AND TARGET keel_qp)
  set(_instances controllers/instantiate_g1_weighted.cpp)
  if(NOT KEEL_TARGET_TESTS_ONLY)
    list(APPEND _instances
      controllers/instantiate_g1_weighted_timed.cpp controllers/instantiate_g1_float.cpp
      controllers/instantiate_g1_selectable.cpp controllers/instantiate_tron1.cpp)
  endif()
  add_library(keel_test_controllers STATIC ${_instances})
  target_include_directories(keel_test_controllers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/controllers)
  target_link_libraries(keel_test_controllers PUBLIC keel::g1 keel::tron1 keel::qp keel::firmware
                        PRIVATE keel::firmware_flags)
  target_compile_options(keel_test_controllers PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fstack-usage>)
  keel_apply_arch_flags(keel_test_controllers)  # KEEL_ARCH_FLAGS, as the QP solver (cmake/KeelRobot.cmake)
  add_library(keel::test_controllers ALIAS keel_test_controllers)
endif()
