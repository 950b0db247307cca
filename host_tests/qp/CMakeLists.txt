# QP solver: fixture reader, long-double KKT checks, tests, keel-qp-bench, Google Benchmark.
add_library(keel_qp_fixtures STATIC fixture_io.cpp kkt_check.cpp qp_case_io.cpp)
target_include_directories(keel_qp_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(keel_qp_fixtures PUBLIC keel::qp)

add_executable(keel-qp-bench keel_qp_bench.cpp)
target_link_libraries(keel-qp-bench PRIVATE keel_qp_fixtures keel_cli_number)

keel_add_gtest(keel_qp_fixtures_test SOURCES qp_fixtures_test.cpp LIBS keel_qp_fixtures LABELS qp)
keel_add_gtest(keel_qp_random_test SOURCES qp_random_test.cpp LIBS keel_qp_fixtures LABELS qp)
keel_add_gtest(keel_qp_api_test SOURCES qp_api_test.cpp LIBS keel_qp_fixtures ALLOC_COUNTER LABELS qp)
keel_add_gtest(keel_qp_presolve_test SOURCES qp_presolve_test.cpp LIBS keel_qp_fixtures LABELS qp)
# keel-qp-bench as users run it: exit status, summary, and its solution file against the shared
# references. Host only: it starts the tool with popen(), which a cross build's emulator
# (qemu-aarch64 for the test binary) would not apply to the child.
if(NOT CMAKE_CROSSCOMPILING)
  keel_add_gtest(keel_qp_bench_cli_test SOURCES qp_bench_cli_test.cpp LIBS keel_qp_fixtures LABELS qp)
  target_compile_definitions(keel_qp_bench_cli_test PRIVATE KEEL_QP_BENCH="$<TARGET_FILE:keel-qp-bench>")
  add_dependencies(keel_qp_bench_cli_test keel-qp-bench)
endif()
# Fuzzer findings (regressions/README.md): the status is checked for truth, case by case.
keel_add_gtest(keel_qp_regression_test SOURCES qp_regression_test.cpp LIBS keel_qp_fixtures LABELS qp)
target_compile_definitions(keel_qp_regression_test PRIVATE
  KEEL_QP_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/regressions")

# Google Benchmark (kept here, not in host_tests/bench/, which another part of the project owns).
# Host only: cross builds (KEEL_TARGET_TESTS_ONLY) have no Google Benchmark.
if(NOT KEEL_TARGET_TESTS_ONLY)
  add_executable(keel_qp_gbench qp_gbench.cpp)
  target_link_libraries(keel_qp_gbench PRIVATE keel_qp_fixtures benchmark::benchmark)
  target_compile_definitions(keel_qp_gbench PRIVATE KEEL_QP_FIXTURES_DIR="${KEEL_QP_FIXTURES_DIR}")
endif()
