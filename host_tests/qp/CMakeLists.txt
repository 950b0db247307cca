# QP solver: fixture reader, long-double KKT checks, tests, keel-qp-bench, Google Benchmark.
add_library(keel_qp_fixtures STATIC fixture_io.cpp kkt_check.cpp)
target_include_directories(keel_qp_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(keel_qp_fixtures PUBLIC keel::qp)

add_executable(keel-qp-bench keel_qp_bench.cpp)
target_link_libraries(keel-qp-bench PRIVATE keel_qp_fixtures)
