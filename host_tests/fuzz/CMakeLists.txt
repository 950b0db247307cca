# Fuzzing (issue 8), README.md in this folder.
#
# KEEL_FUZZ=ON (clang only; `./keel test` configures build-fuzz/ with clang++ 14):
#   keel_fuzz_codegen  the generator on mutated URDFs + specs (fuzz_codegen.cpp)
#   keel_fuzz_qp       the QP solver on decoded random / adversarial problems (fuzz_qp.cpp)
#   built with -fsanitize=fuzzer,address,undefined; CTests (label fuzz) run each for
#   KEEL_FUZZ_SECONDS on a copy of the seed corpus in corpus/.
# KEEL_FUZZ_REPLAY_DIR=<dir> (any host build with tests): every <name>.urdf (+ <name>.spec) the
#   codegen fuzzer accepted (KEEL_FUZZ_ACCEPTED_DIR) is generated with keel_add_robot(), compiled
#   and checked against Simbody by the robot parity test (CTest names fz<hash>.*, labels
#   simbody;parity).
set(KEEL_FUZZ_SECONDS 30 CACHE STRING "Seconds per fuzzer in the CTest short runs")
set(_src ${PROJECT_SOURCE_DIR})

if(KEEL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KEEL_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g -O1)
  find_package(urdfdom REQUIRED)
  find_path(KEEL_TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
  add_executable(keel_fuzz_codegen fuzz_codegen.cpp
    ${_src}/codegen/src/urdf_reader.cpp ${_src}/codegen/src/spec.cpp ${_src}/codegen/src/model_builder.cpp
    ${_src}/codegen/src/emit_util.cpp ${_src}/codegen/src/emit_model.cpp ${_src}/codegen/src/emit_kinematics.cpp
    ${_src}/codegen/src/emit_crba.cpp ${_src}/codegen/src/emit_rnea.cpp ${_src}/codegen/src/emit_centroidal.cpp
    ${_src}/codegen/src/emit_local.cpp ${_src}/codegen/src/emit_dynamics.cpp ${_src}/codegen/src/output.cpp)
  target_include_directories(keel_fuzz_codegen PRIVATE ${_src}/codegen/src)
  target_include_directories(keel_fuzz_codegen SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${KEEL_TINYXML_INCLUDE_DIR})
  target_link_libraries(keel_fuzz_codegen PRIVATE urdfdom::urdfdom_model Eigen3::Eigen)

  add_executable(keel_fuzz_qp fuzz_qp.cpp ${_src}/host_tests/qp/kkt_check.cpp ${_src}/host_tests/qp/fixture_io.cpp)
  target_include_directories(keel_fuzz_qp PRIVATE ${_src}/host_tests/qp)
  target_link_libraries(keel_fuzz_qp PRIVATE keel::firmware keel::deterministic)

  foreach(f codegen qp)
    target_compile_options(keel_fuzz_${f} PRIVATE ${_fuzz_flags})
    target_link_options(keel_fuzz_${f} PRIVATE ${_fuzz_flags})
    # short run: a fresh copy of the seed corpus (new inputs go there, the repository stays clean)
    set(_work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${f})
    add_test(NAME keel_fuzz_${f}_short
      COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:keel_fuzz_${f}> -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${f}
              -DWORK=${_work} -DSECONDS=${KEEL_FUZZ_SECONDS} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
    set_tests_properties(keel_fuzz_${f}_short PROPERTIES LABELS fuzz TIMEOUT 600)
  endforeach()
endif()

if(KEEL_FUZZ_REPLAY_DIR AND COMMAND keel_add_robot)
  # The parity test links GTest::gtest_main; imported targets are scoped to the directory that
  # found them (host_tests/), and this folder is added from the top level.
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  file(GLOB _accepted ${KEEL_FUZZ_REPLAY_DIR}/*.urdf)
  set(_i 0)
  foreach(u ${_accepted})
    get_filename_component(_stem ${u} NAME_WE)
    string(REGEX REPLACE "[^A-Za-z0-9_]" "_" _stem "${_stem}")
    set(_spec "")
    get_filename_component(_dir ${u} DIRECTORY)
    get_filename_component(_base ${u} NAME_WE)
    if(EXISTS ${_dir}/${_base}.spec)
      set(_spec SPEC ${_dir}/${_base}.spec)
    endif()
    keel_add_robot(NAME fz${_stem} URDF ${u} ${_spec})
    math(EXPR _i "${_i} + 1")
  endforeach()
  message(STATUS "keel fuzz replay: ${_i} accepted inputs from ${KEEL_FUZZ_REPLAY_DIR}")
endif()
