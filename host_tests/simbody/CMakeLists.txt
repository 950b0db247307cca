# Simbody reference: URDF -> Simbody builder (independent of codegen/), Keel <-> Simbody state
# conversions, reference dynamics, the generic per-robot parity test and keel-parity-report.
find_package(Simbody REQUIRED)
find_package(urdfdom REQUIRED)

# Every Simbody translation unit must be compiled WITHOUT NDEBUG: Debian's Simbody was built
# without it and a class layout depends on it (Release flags segfault in realizeTopology()).
if(NOT TARGET keel_simbody_flags)
  add_library(keel_simbody_flags INTERFACE)
  target_compile_options(keel_simbody_flags INTERFACE -UNDEBUG)
  target_include_directories(keel_simbody_flags SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
  target_link_libraries(keel_simbody_flags INTERFACE SimTKsimbody SimTKmath SimTKcommon)
endif()

add_library(keel_simbody_ref STATIC
  src/urdf_simbody_model.cpp
  src/keel_state_map.cpp
  src/simbody_reference.cpp)
target_include_directories(keel_simbody_ref PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# keel::deterministic PUBLIC: it defines EIGEN_DONT_VECTORIZE, which changes the layout of
# fixed-size Eigen members (Reference's Vec6); every TU sharing these headers with the
# generated code must agree on it.
target_link_libraries(keel_simbody_ref PUBLIC keel_simbody_flags keel::deterministic Eigen3::Eigen
  urdfdom::urdfdom_model)

keel_add_gtest(keel_simbody_model_test
  SOURCES test/simbody_model_test.cpp test/synthetic_urdf_test.cpp
  LIBS keel_simbody_ref
  LABELS simbody)

set(KEEL_SIMBODY_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "host_tests/simbody")

# keel_add_robot_parity_test(NAME <robot> URDF <file> TARGET <lib target>)
# Builds test/robot_parity_test.cpp once for this robot against its generated library and
# registers it with CTest (test names prefixed "<robot>."), plus keel-reference-vectors-<robot>.
# The generated header is <robot>_dynamics.hpp in namespace keel::<robot>; the op frames'
# parent links and offsets (kOpFrameLink, kOpFrameXyz, kOpFrameRpy), the joint order and the
# armature are read from the generated model (generated_frames.hpp); everything computed comes
# from Simbody.
function(keel_add_robot_parity_test)
  cmake_parse_arguments(P "" "NAME;URDF;TARGET" "" ${ARGN})
  if(NOT P_NAME OR NOT P_URDF OR NOT P_TARGET)
    message(FATAL_ERROR "keel_add_robot_parity_test: NAME, URDF and TARGET are required")
  endif()
  set(test keel_parity_${P_NAME}_test)
  add_executable(${test} ${KEEL_SIMBODY_DIR}/test/robot_parity_test.cpp)
  target_link_libraries(${test} PRIVATE keel_simbody_ref ${P_TARGET} GTest::gtest_main)
  target_compile_definitions(${test} PRIVATE
    KEEL_ROBOT_HEADER="${P_NAME}_dynamics.hpp"
    KEEL_ROBOT_NS=keel::${P_NAME}
    KEEL_ROBOT_NAME="${P_NAME}"
    KEEL_ROBOT_URDF="${P_URDF}")
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${P_NAME}."
    PROPERTIES LABELS "simbody;parity")

  # Reference vectors for cross-target tests (README.md, "Reference vectors").
  set(tool keel-reference-vectors-${P_NAME})
  add_executable(${tool} ${KEEL_SIMBODY_DIR}/reference_vectors.cpp)
  target_link_libraries(${tool} PRIVATE keel_simbody_ref ${P_TARGET})
  target_include_directories(${tool} PRIVATE ${KEEL_SIMBODY_DIR}/../common)  # cli_number.hpp
  target_compile_definitions(${tool} PRIVATE
    KEEL_ROBOT_HEADER="${P_NAME}_dynamics.hpp"
    KEEL_ROBOT_NS=keel::${P_NAME}
    KEEL_ROBOT_NAME="${P_NAME}"
    KEEL_ROBOT_URDF="${P_URDF}")
endfunction()

if(TARGET keel_g1)
  keel_add_robot_parity_test(NAME g1 URDF ${KEEL_MODELS_DIR}/g1_29dof.urdf TARGET keel_g1)
  add_executable(keel-parity-report parity_report.cpp)
  target_link_libraries(keel-parity-report PRIVATE keel_simbody_ref keel_g1)
  target_include_directories(keel-parity-report PRIVATE ${KEEL_SIMBODY_DIR}/../common)  # cli_number.hpp
  target_compile_definitions(keel-parity-report PRIVATE
    KEEL_MODELS_DIR="${KEEL_MODELS_DIR}" KEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # `./keel parity` as users run it, on 50 states (the timings are printed, not judged: the
  # benchmarks own speed): exit 0 and every quantity within 1e-10 of Simbody; bad counts refused.
  add_test(NAME keel_parity_report_smoke COMMAND keel-parity-report --states 50)
  set_tests_properties(keel_parity_report_smoke PROPERTIES LABELS "simbody;parity"
    PASS_REGULAR_EXPRESSION "parity: PASS" FAIL_REGULAR_EXPRESSION "FAIL")
  add_test(NAME keel_parity_report_bad_count COMMAND keel-parity-report --states 10x)
  set_tests_properties(keel_parity_report_bad_count PROPERTIES LABELS "simbody;parity"
    PASS_REGULAR_EXPRESSION "--states needs a whole number in \\[1, 10000000\\] \\(got \"10x\"\\)")
endif()
if(TARGET keel_tron1)
  keel_add_robot_parity_test(NAME tron1 URDF ${KEEL_MODELS_DIR}/pointfoot_PF_TRON1A.urdf TARGET keel_tron1)
endif()

# End to end on a URDF that is neither robot (oblique and negative axes, prismatic, continuous,
# inertial rpy, a massless link inside a chain of fixed joints), through the user-facing path:
# keel_add_robot() generates it at build time without a spec and calls the function above.
if(COMMAND keel_add_robot AND TARGET keel-codegen)
  keel_add_robot(NAME synthetic URDF ${CMAKE_CURRENT_SOURCE_DIR}/data/synthetic_tree.urdf)
endif()
