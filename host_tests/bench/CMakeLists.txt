# keel_dynamics_bench: Google Benchmark of every generated function on both robots and of the
# fused WBC update of the G1. Run pinned, e.g.
#   taskset -c 1 build/host_tests/bench/keel_dynamics_bench --benchmark_min_time=0.2
add_executable(keel_dynamics_bench dynamics_bench.cpp)
target_include_directories(keel_dynamics_bench PRIVATE ${KEEL_HOST_TESTS_DIR}/codegen)
target_link_libraries(keel_dynamics_bench PRIVATE keel::g1 keel::tron1 benchmark::benchmark)

# keel_dynamics_count: N calls of one G1 function, for callgrind instruction counts.
add_executable(keel_dynamics_count dynamics_count.cpp)
target_include_directories(keel_dynamics_count PRIVATE ${KEEL_HOST_TESTS_DIR}/codegen)
target_link_libraries(keel_dynamics_count PRIVATE keel::g1)
