# Tests of keel-codegen, of keel_add_robot() and of the committed generated dynamics.

# Robots generated at build time through keel_add_robot() (the user-facing path):
#   arm           the branching test robot, fixed base, custom joint order, armature
#   arm_floating  the same URDF without a spec (floating base, frame per link, file order)
#   *_noarm       the spec with every armature set to 0 (armature test)
keel_add_robot(NAME arm URDF ${CMAKE_CURRENT_SOURCE_DIR}/robots/test_arm.urdf
               SPEC ${CMAKE_CURRENT_SOURCE_DIR}/robots/test_arm.spec)
keel_add_robot(NAME arm_floating URDF ${CMAKE_CURRENT_SOURCE_DIR}/robots/test_arm.urdf)

function(keel_zero_armature_spec in out robot)
  file(READ "${in}" text)
  string(REGEX REPLACE "(^|\n)robot[ \t]+[A-Za-z0-9_]+" "\\1robot ${robot}" text "${text}")
  string(REGEX REPLACE "(^|\n)(joint[ \t]+[A-Za-z0-9_]+[ \t]+)[0-9.eE+-]+" "\\1\\20" text "${text}")
  file(CONFIGURE OUTPUT "${out}" CONTENT "${text}" @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${in}")
endfunction()
set(noarm_dir ${CMAKE_CURRENT_BINARY_DIR}/noarm_specs)
keel_zero_armature_spec(${PROJECT_SOURCE_DIR}/models/g1/g1.spec ${noarm_dir}/g1_noarm.spec g1_noarm)
keel_zero_armature_spec(${PROJECT_SOURCE_DIR}/models/tron1/tron1.spec ${noarm_dir}/tron1_noarm.spec tron1_noarm)
keel_zero_armature_spec(${CMAKE_CURRENT_SOURCE_DIR}/robots/test_arm.spec ${noarm_dir}/arm_noarm.spec arm_noarm)
keel_add_robot(NAME g1_noarm URDF ${KEEL_MODELS_DIR}/g1_29dof.urdf SPEC ${noarm_dir}/g1_noarm.spec)
keel_add_robot(NAME tron1_noarm URDF ${KEEL_MODELS_DIR}/pointfoot_PF_TRON1A.urdf SPEC ${noarm_dir}/tron1_noarm.spec)
keel_add_robot(NAME arm_noarm URDF ${CMAKE_CURRENT_SOURCE_DIR}/robots/test_arm.urdf SPEC ${noarm_dir}/arm_noarm.spec)

keel_add_gtest(keel_codegen_dynamics_test
  SOURCES dynamics_consistency_test.cpp
  LIBS keel::g1 keel::tron1 keel::arm keel::arm_floating
  LABELS codegen)

keel_add_gtest(keel_codegen_armature_test
  SOURCES armature_test.cpp
  LIBS keel::g1 keel::tron1 keel::arm keel::g1_noarm keel::tron1_noarm keel::arm_noarm
  LABELS codegen)

keel_add_gtest(keel_codegen_alloc_test
  SOURCES alloc_test.cpp
  LIBS keel::g1 keel::tron1 keel::arm
  LABELS codegen
  ALLOC_ONLY)

keel_add_gtest(keel_floating_base_test
  SOURCES floating_base_test.cpp
  LIBS keel::firmware
  LABELS unit)

keel_add_gtest(keel_codegen_cli_test
  SOURCES cli_test.cpp
  LABELS codegen)
add_dependencies(keel_codegen_cli_test keel-codegen)
target_compile_definitions(keel_codegen_cli_test PRIVATE
  KEEL_CODEGEN_EXE="$<TARGET_FILE:keel-codegen>"
  KEEL_TEST_ROBOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/robots"
  KEEL_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/cli_tmp")

# keel_add_robot() from a user's own project: through add_subdirectory() of this checkout and
# through find_package(keel) after cmake --install (host_tests/codegen/external_project).
add_test(NAME keel_add_robot_external_project
  COMMAND ${CMAKE_COMMAND}
    -DKEEL_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DKEEL_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/external_project
    -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/external_project
    -DKEEL_MODELS_DIR=${KEEL_MODELS_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/external_project/run.cmake)
set_tests_properties(keel_add_robot_external_project PROPERTIES LABELS codegen TIMEOUT 900
                     COST 60)  # ~55 s (CMake configure and build): started first in a fresh tree
