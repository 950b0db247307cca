# Host tests (GoogleTest + CTest), Simbody reference, benchmarks.
#
# Cross targets (KEEL_BUILD_TARGET_TESTS, KEEL_BUILD_TESTS off): GoogleTest is compiled for the
# target from KEEL_GTEST_SOURCE_DIR, there is no Simbody and no Google Benchmark, and only the
# folders in KEEL_TARGET_TEST_DIRS are added. Such a folder must not need Simbody or benchmark;
# it can test KEEL_TARGET_TESTS_ONLY to skip a host-only part. CTest runs the binaries under
# CMAKE_CROSSCOMPILING_EMULATOR (gtest_discover_tests uses it too).
if(KEEL_BUILD_TESTS)
  set(KEEL_TARGET_TESTS_ONLY FALSE)
  find_package(GTest CONFIG REQUIRED)
  find_package(benchmark CONFIG REQUIRED)
else()
  set(KEEL_TARGET_TESTS_ONLY TRUE)
  set(KEEL_TARGET_TEST_DIRS "common;math;qp;dynamics;determinism;timing" CACHE STRING
      "host_tests/ folders built for a cross target (Simbody-free)")
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  add_subdirectory(${KEEL_GTEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  foreach(t gtest gtest_main gmock gmock_main)  # googletest >= 1.11 defines these itself
    if(NOT TARGET GTest::${t})
      add_library(GTest::${t} ALIAS ${t})
    endif()
  endforeach()
endif()
find_package(Threads REQUIRED)
include(GoogleTest)

# keel_test_support: the allocation counter and small shared test helpers.
add_library(keel_test_support STATIC common/alloc_counter.cpp)
target_include_directories(keel_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(keel_test_support PUBLIC GTest::gtest Eigen3::Eigen)
if(KEEL_SANITIZE)
  target_compile_definitions(keel_test_support PUBLIC KEEL_SANITIZE)
endif()

# keel_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [ALLOC_COUNTER | ALLOC_ONLY] [RUN_SERIAL])
# ALLOC_COUNTER links the counting malloc/operator new replacement into the binary (not with
# KEEL_SANITIZE: the allocation tests then report SKIPPED, see common/alloc_counter.hpp).
# ALLOC_ONLY: the same, for a binary whose every test needs the replacement; the sanitizer build
# leaves it out (it would compile a binary of skipped tests).
# RUN_SERIAL: ctest runs these tests alone (wall-clock timing tests on the 2-core machines).
function(keel_add_gtest name)
  cmake_parse_arguments(T "ALLOC_COUNTER;ALLOC_ONLY;RUN_SERIAL" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(T_ALLOC_ONLY)
    if(KEEL_SANITIZE)
      return()
    endif()
    set(T_ALLOC_COUNTER TRUE)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE keel_test_support GTest::gtest_main ${T_LIBS})
  if(T_ALLOC_COUNTER AND NOT KEEL_SANITIZE)  # sanitizer build: those tests skip themselves
    target_sources(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common/alloc_replace.cpp)
  endif()
  target_compile_definitions(${name} PRIVATE
    KEEL_MODELS_DIR="${KEEL_MODELS_DIR}" KEEL_QP_FIXTURES_DIR="${KEEL_QP_FIXTURES_DIR}"
    KEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(serial FALSE)
  if(T_RUN_SERIAL)
    set(serial TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}" RUN_SERIAL ${serial})
  if(T_ALLOC_COUNTER)
    # Built by keel_uninstrumented_tests, with label alloc on every test of the binary: `./keel
    # test` runs them in build/ (the sanitizer build skips the allocation tests). The label is not
    # set through PROPERTIES above: a list value loses its separators on the way to the discovery
    # script (CMake 3.25). CTest includes this file after the discovered tests (${name}_TESTS).
    set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_alloc_label.cmake)
    set(labels ${T_LABELS} alloc)
    file(WRITE ${labels_file}
         "foreach(t IN LISTS ${name}_TESTS)\n"
         "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${labels}\")\n"
         "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
    set_property(GLOBAL APPEND PROPERTY KEEL_ALLOC_TEST_TARGETS ${name})
  endif()
endfunction()
set(KEEL_HOST_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# keel_cli_number: strict number arguments for the host tools (common/cli_number.hpp).
add_library(keel_cli_number INTERFACE)
target_include_directories(keel_cli_number INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)

# One folder per concern; each has its own CMakeLists.txt.
# simbody before codegen: it defines keel_add_robot_parity_test(), which keel_add_robot() calls.
set(_keel_test_dirs common math simbody codegen qp wbc sim bench timing)
if(KEEL_TARGET_TESTS_ONLY)
  set(_keel_test_dirs ${KEEL_TARGET_TEST_DIRS})
endif()
if(NOT KEEL_BUILD_CODEGEN)
  list(REMOVE_ITEM _keel_test_dirs codegen)  # generator tests need keel-codegen
endif()
foreach(sub ${_keel_test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
