# WBC host tests (firmware_lib/include/keel/wbc).
keel_add_gtest(keel_wbc_geometry_test
  SOURCES convex_hull_test.cpp cop_test.cpp friction_test.cpp so3_test.cpp formulation_test.cpp col_piv_qr_test.cpp
          task_projection_test.cpp
  LIBS keel::firmware keel::deterministic
  LABELS wbc)
# Gait layer (wbc/gait): schedule, footstep rule, swing trajectories (issue 7, TRON1 stepping).
keel_add_gtest(keel_wbc_gait_test
  SOURCES gait_test.cpp
  LIBS keel::firmware keel::deterministic
  LABELS wbc)
keel_add_gtest(keel_wbc_contact_test
  SOURCES contact_ramp_test.cpp
  LIBS keel::firmware keel::deterministic
  LABELS wbc)
# The synthetic-robot controllers the tests share (mock_controllers/mock_controllers.hpp), compiled
# once under the firmware flags (-fno-exceptions -fno-rtti -Werror): also the check that the
# controller headers compile as firmware, double and float, point forces and edge cones.
# Two libraries: the allocation test (keel_wbc_alloc_test, built uninstrumented in CI) needs only
# the point-force and 4-edge-cone controllers; the tests link both.
add_library(keel_wbc_mock_controllers STATIC
  mock_controllers/instantiate_mock.cpp mock_controllers/instantiate_mock_cone.cpp)
target_include_directories(keel_wbc_mock_controllers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_SOURCE_DIR}/mock_controllers)
target_link_libraries(keel_wbc_mock_controllers PUBLIC keel::firmware PRIVATE keel::firmware_flags)
add_library(keel_wbc_mock_controllers_more STATIC
  mock_controllers/instantiate_mock_weak.cpp mock_controllers/instantiate_mock_f32_cone6.cpp)
target_link_libraries(keel_wbc_mock_controllers_more PUBLIC keel_wbc_mock_controllers
                      PRIVATE keel::firmware_flags)

keel_add_gtest(keel_wbc_controller_mock_test
  SOURCES controller_mock_test.cpp
  LIBS keel::firmware keel::deterministic keel_wbc_mock_controllers_more
  LABELS wbc)
# Fault statuses (issue 8): stale input, run-time torque-limit scale.
keel_add_gtest(keel_wbc_controller_faults_test
  SOURCES controller_faults_test.cpp
  LIBS keel::firmware keel::deterministic keel_wbc_mock_controllers_more
  LABELS wbc)
# WBIC/WBLC: a failed task projection (indefinite M) → kProjectionFailed and the fallback law.
if(TARGET keel_qp)
  keel_add_gtest(keel_wbc_projection_status_test
    SOURCES projection_status_test.cpp
    LIBS keel::firmware keel::qp keel::deterministic
    LABELS wbc)
endif()

# With the generated G1 dynamics and the QP solver: full controller ticks.
if(TARGET keel_g1 AND TARGET keel_qp)
  keel_add_gtest(keel_wbc_g1_test
    SOURCES g1_stance_test.cpp
    LIBS keel::g1 keel::qp keel::test_controllers
    LABELS wbc)
endif()

# No allocation per tick: the G1 (every formulation) and the synthetic robot (alloc_test.cpp).
if(TARGET keel_g1 AND TARGET keel_qp)
  keel_add_gtest(keel_wbc_alloc_test
    SOURCES alloc_test.cpp
    LIBS keel::g1 keel::qp keel::test_controllers keel_wbc_mock_controllers
    LABELS wbc
    ALLOC_ONLY)
endif()

if(TARGET keel_g1 AND TARGET keel_qp)
  keel_add_gtest(keel_wbc_g1_robust_test
    SOURCES g1_robust_test.cpp
    LIBS keel::g1 keel::qp keel::test_controllers
    LABELS wbc)
endif()

if(TARGET keel_g1 AND TARGET keel_qp)
  add_executable(keel_wbc_tick_timing tick_timing.cpp)
  target_link_libraries(keel_wbc_tick_timing PRIVATE keel::g1 keel::qp keel::firmware keel::test_controllers keel_cli_number)
endif()

if(TARGET keel_tron1 AND TARGET keel_qp)
  add_library(keel_wbc_gait_firmware STATIC gait_instantiate.cpp)
  target_link_libraries(keel_wbc_gait_firmware PUBLIC keel::tron1 keel::qp keel::test_controllers
                        PRIVATE keel::firmware_flags)
  keel_add_gtest(keel_wbc_gait_tron1_test
    SOURCES gait_tron1_test.cpp
    LIBS keel::tron1 keel::qp keel::test_controllers keel_wbc_gait_firmware
    LABELS wbc
    ALLOC_COUNTER)
  keel_add_gtest(keel_wbc_tron1_test
    SOURCES tron1_stance_test.cpp
    LIBS keel::tron1 keel::qp keel::test_controllers
    LABELS wbc)
endif()

# The G1 controller with every formulation under the firmware flags (-fno-exceptions -fno-rtti
# -Werror, -fstack-usage): keel_test_controllers (host_tests/common/controllers), which the
# tests below link instead of compiling their own copies.

# Scalar = float against double on the recorded controller-tick states (generated dynamics and
# controller torques; tolerances in the file header).
if(TARGET keel_g1 AND TARGET keel_tron1 AND TARGET keel_qp)
  keel_add_gtest(keel_wbc_float_accuracy_test
    SOURCES float_accuracy_test.cpp
    LIBS keel::g1 keel::tron1 keel::qp keel::test_controllers
    LABELS wbc)
  target_include_directories(keel_wbc_float_accuracy_test PRIVATE
    ${PROJECT_SOURCE_DIR}/host_tests/firmware/recorded ${PROJECT_SOURCE_DIR}/host_tests/firmware/workloads)
endif()

# The hierarchical QP, WBIC, WBLC and momentum-based formulations on the G1 (issue 7).
if(TARGET keel_g1 AND TARGET keel_qp)
  keel_add_gtest(keel_wbc_formulations_g1_test
    SOURCES formulations_g1_test.cpp
    LIBS keel::g1 keel::qp keel::test_controllers
    LABELS wbc)
endif()
