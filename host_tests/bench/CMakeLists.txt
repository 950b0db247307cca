# keel_dynamics_bench: Google Benchmark of every generated function on both robots and of the
# fused WBC update of the G1. Run pinned, e.g.
#   taskset -c 1 build/host_tests/bench/keel_dynamics_bench --benchmark_min_time=0.2
add_executable(keel_dynamics_bench dynamics_bench.cpp)
target_include_directories(keel_dynamics_bench PRIVATE ${KEEL_HOST_TESTS_DIR}/codegen)
target_link_libraries(keel_dynamics_bench PRIVATE keel::g1 keel::tron1 benchmark::benchmark)

# keel_dynamics_count: N calls of one G1 function, for callgrind instruction counts.
add_executable(keel_dynamics_count dynamics_count.cpp)
target_include_directories(keel_dynamics_count PRIVATE ${KEEL_HOST_TESTS_DIR}/codegen)
target_link_libraries(keel_dynamics_count PRIVATE keel::g1 keel_cli_number)

# keel_g1_pass_footprint (built on request only): the G1 update's passes timed alone and back to
# back, i.e. what the code footprint costs (codegen/README.md). Compiles the generated TU itself,
# so it does not link keel::g1; same flags as keel::g1.
add_executable(keel_g1_pass_footprint EXCLUDE_FROM_ALL pass_footprint_g1.cpp)
target_include_directories(keel_g1_pass_footprint PRIVATE ${PROJECT_SOURCE_DIR}/generated/g1)
target_link_libraries(keel_g1_pass_footprint PRIVATE keel::firmware keel::deterministic)
keel_apply_dynamics_arch_flags(keel_g1_pass_footprint)
