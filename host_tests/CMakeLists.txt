# Host tests (GoogleTest + CTest), Simbody reference, benchmarks. Host only.
find_package(GTest CONFIG REQUIRED)
find_package(benchmark CONFIG REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

# keel_test_support: the allocation counter and small shared test helpers.
add_library(keel_test_support STATIC common/alloc_counter.cpp)
target_include_directories(keel_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(keel_test_support PUBLIC GTest::gtest Eigen3::Eigen)

# keel_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [ALLOC_COUNTER] [RUN_SERIAL])
# ALLOC_COUNTER links the counting malloc/operator new replacement into the binary.
# RUN_SERIAL: ctest runs these tests alone (wall-clock timing tests on the 2-core machines).
function(keel_add_gtest name)
  cmake_parse_arguments(T "ALLOC_COUNTER;RUN_SERIAL" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE keel_test_support GTest::gtest_main ${T_LIBS})
  if(T_ALLOC_COUNTER)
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
endfunction()
set(KEEL_HOST_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# One folder per concern; each has its own CMakeLists.txt.
# simbody before codegen: it defines keel_add_robot_parity_test(), which keel_add_robot() calls.
foreach(sub common simbody codegen qp wbc sim bench timing)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
