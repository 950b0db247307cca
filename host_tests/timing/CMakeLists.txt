# Cross targets (KEEL_TARGET_TESTS_ONLY, e.g. aarch64 under qemu-aarch64): only the Simbody-free
# determinism pieces (the torque hash program and its run-to-run test) are built; the wall-clock
# loop tests are host-only.
if(TARGET keel_g1 AND TARGET keel_qp)
  # keel_g1_torque_hash: hash of 10 s of commanded G1 torques (torque_hash.hpp), printed.
  add_executable(keel_g1_torque_hash torque_hash_main.cpp)
  target_link_libraries(keel_g1_torque_hash PRIVATE keel::g1 keel::qp keel::firmware keel::deterministic keel::test_controllers)
  # With the host build's binary at hand (KEEL_HOST_TORQUE_HASH: `./keel cross` passes it for
  # aarch64, `./keel test` for the sanitizer build, clang -O1 with ASan + UBSan): this build's
  # 10 s hash and torque bit patterns must equal the host's (compare_torque_hash.cmake; on a
  # cross target run under its emulator); otherwise the program runs alone (exit status: every
  # tick kOk).
  set(KEEL_HOST_TORQUE_HASH "" CACHE FILEPATH
      "the host build's keel_g1_torque_hash, compared bitwise with this build's (empty: no comparison)")
  if(KEEL_HOST_TORQUE_HASH)
    add_test(NAME keel_timing_torque_hash_vs_host
             COMMAND ${CMAKE_COMMAND} -DHOST=${KEEL_HOST_TORQUE_HASH} -DTARGET=$<TARGET_FILE:keel_g1_torque_hash>
                     "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}" -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_torque_hash.cmake)
    set_tests_properties(keel_timing_torque_hash_vs_host PROPERTIES LABELS "timing;determinism" TIMEOUT 600)
  else()
    add_test(NAME keel_timing_torque_hash COMMAND keel_g1_torque_hash)
    set_tests_properties(keel_timing_torque_hash PROPERTIES LABELS "timing;determinism")
  endif()
  keel_add_gtest(keel_timing_determinism_test SOURCES torque_hash_test.cpp
                 LIBS keel::g1 keel::qp keel::deterministic keel::test_controllers LABELS determinism)
  if(KEEL_TARGET_TESTS_ONLY)
    # Under QEMU a G1 tick costs ~2.3 ms: the in-process run-to-run check runs 3 s there (the
    # 10 s sequence is keel_timing_torque_hash_vs_host's, bitwise against the host).
    target_compile_definitions(keel_timing_determinism_test PRIVATE KEEL_TORQUE_HASH_TICKS=3000)
  endif()
  # aarch64 (the G1's own computers): the instruction-count gate's regions counted under
  # qemu-aarch64 by a QEMU plugin (qemu_insn_plugin.c, a host shared object built with the host C
  # compiler), with the bound derived as on the host and the ratios to the host's budgets.
  # A measurement, not a test (about 2 min under QEMU, CI time):
  #   cmake --build build-aarch64 --target keel_aarch64_tick_count
  if(KEEL_TARGET_TESTS_ONLY AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    add_executable(keel_g1_tick_count EXCLUDE_FROM_ALL tick_count.cpp)
    target_compile_definitions(keel_g1_tick_count PRIVATE KEEL_TICK_COUNT_QEMU=1)
    target_link_libraries(keel_g1_tick_count PRIVATE keel::g1 keel::qp keel::firmware keel::deterministic
                          keel::test_controllers)
    set(_plugin ${CMAKE_CURRENT_BINARY_DIR}/libkeel_qemu_insn.so)
    add_custom_command(OUTPUT ${_plugin}
                       COMMAND ${KEEL_HOST_C_COMPILER} -std=c11 -O2 -Wall -Wextra -Werror -shared -fPIC
                               -o ${_plugin} ${CMAKE_CURRENT_SOURCE_DIR}/qemu_insn_plugin.c
                       DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/qemu_insn_plugin.c
                       COMMENT "Building the QEMU instruction-count plugin (host)")
    add_custom_target(keel_qemu_insn_plugin ALL DEPENDS ${_plugin})
    # The plugin against a known count (qemu_insn_plugin_check.c): under a second, in CI.
    add_executable(keel_qemu_insn_plugin_check qemu_insn_plugin_check.c)
    add_test(NAME keel_qemu_insn_plugin_check
             COMMAND ${CMAKE_COMMAND} "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}" -DPLUGIN=${_plugin}
                     -DPROGRAM=$<TARGET_FILE:keel_qemu_insn_plugin_check> -DDIR=${CMAKE_CURRENT_BINARY_DIR}/qemu_check
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/qemu_insn_plugin_check.cmake)
    set_tests_properties(keel_qemu_insn_plugin_check PROPERTIES LABELS "timing;budget" TIMEOUT 120)
    add_custom_target(keel_aarch64_tick_count
                      COMMAND ${CMAKE_COMMAND} "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}" -DPLUGIN=${_plugin}
                              -DPROGRAM=$<TARGET_FILE:keel_g1_tick_count>
                              -DBUDGETS=${CMAKE_CURRENT_SOURCE_DIR}/instruction_budgets.txt
                              -DDIR=${CMAKE_CURRENT_BINARY_DIR}/qemu_count
                              -P ${CMAKE_CURRENT_SOURCE_DIR}/qemu_tick_count.cmake
                      DEPENDS keel_g1_tick_count ${_plugin}
                      USES_TERMINAL VERBATIM
                      COMMENT "G1 tick instruction counts on aarch64 under QEMU (about 2 min)")
  endif()
endif()
# keel_g1_tick_bench: full-tick timing per tick type, >= 100 000 ticks each (tick_bench.cpp):
#   taskset -c 1 build/host_tests/timing/keel_g1_tick_bench [ticks] [double|single|switch|capped|all]
#                                                          [back-to-back|paced]
# Not a CTest gate (wall clock on shared machines); keel_timing_tick_bench_smoke runs it short.
# In a cross build (aarch64) it is built on request only, to run on the robot's computer:
#   cmake --build build-aarch64 --target keel_g1_tick_bench
if(TARGET keel_g1 AND TARGET keel_qp)
  if(KEEL_TARGET_TESTS_ONLY)
    # the timed controller is not in a cross build's keel_test_controllers (host_tests/common)
    add_executable(keel_g1_tick_bench EXCLUDE_FROM_ALL tick_bench.cpp
                   ${KEEL_HOST_TESTS_DIR}/common/controllers/instantiate_g1_weighted_timed.cpp)
  else()
    add_executable(keel_g1_tick_bench tick_bench.cpp)
    add_test(NAME keel_timing_tick_bench_smoke COMMAND keel_g1_tick_bench 2000)
    # an unknown tick type used to run nothing and exit 0
    add_test(NAME keel_timing_tick_bench_bad_type COMMAND keel_g1_tick_bench 2000 dbl)
    set_tests_properties(keel_timing_tick_bench_bad_type PROPERTIES LABELS timing
      PASS_REGULAR_EXPRESSION "unknown tick type \"dbl\" \\(all, double, single, switch, capped\\)")
    set_tests_properties(keel_timing_tick_bench_smoke PROPERTIES LABELS "timing" RUN_SERIAL TRUE)
    # the paced mode (1 kHz deadlines, SCHED_FIFO where permitted), 2 000 double-support ticks
    add_test(NAME keel_timing_tick_bench_paced_smoke COMMAND keel_g1_tick_bench 2000 double paced)
    set_tests_properties(keel_timing_tick_bench_paced_smoke PROPERTIES LABELS "timing" RUN_SERIAL TRUE)
    add_test(NAME keel_timing_tick_bench_bad_pacing COMMAND keel_g1_tick_bench 2000 double slow)
    set_tests_properties(keel_timing_tick_bench_bad_pacing PROPERTIES LABELS timing
      PASS_REGULAR_EXPRESSION "unknown pacing \"slow\" \\(back-to-back, paced\\)")
  endif()
  target_link_libraries(keel_g1_tick_bench PRIVATE keel::g1 keel::qp keel::firmware keel::loop keel::deterministic
                        keel::test_controllers keel_cli_number)
endif()
if(KEEL_TARGET_TESTS_ONLY)
  return()
endif()

# x86-64 vs aarch64: KEEL_AARCH64_BUILD_DIR names an aarch64 cross build tree
# (cmake/toolchains/aarch64-linux-gnu.cmake, where "timing" is in KEEL_TARGET_TEST_DIRS); the
# test runs its keel_g1_torque_hash under qemu-aarch64 and requires the same hash and torque
# bit patterns as the host binary (compare_torque_hash.cmake, also callable from CI directly).
set(KEEL_AARCH64_BUILD_DIR "" CACHE PATH
    "aarch64 cross build tree whose keel_g1_torque_hash is compared with the host's (empty: no test)")
if(KEEL_AARCH64_BUILD_DIR AND TARGET keel_g1_torque_hash)
  find_program(KEEL_QEMU_AARCH64 qemu-aarch64)
  add_test(NAME keel_timing_torque_hash_aarch64
           COMMAND ${CMAKE_COMMAND} -DHOST=$<TARGET_FILE:keel_g1_torque_hash>
                   -DTARGET=${KEEL_AARCH64_BUILD_DIR}/host_tests/timing/keel_g1_torque_hash
                   "-DEMULATOR=${KEEL_QEMU_AARCH64};-L;/usr/aarch64-linux-gnu"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_torque_hash.cmake)
  set_tests_properties(keel_timing_torque_hash_aarch64 PROPERTIES LABELS "determinism;cross" TIMEOUT 600)
endif()

# Real-time loop tests (issue 5): histogram, fake-clock overrun policy, bare-metal clock
# policy, SPSC channel under contention, real-clock 1 kHz run, allocation guard, RT setup.
keel_add_gtest(keel_loop_histogram_test SOURCES histogram_test.cpp LIBS keel::loop LABELS unit)
keel_add_gtest(keel_loop_runner_test SOURCES loop_runner_test.cpp LIBS keel::loop LABELS unit)
keel_add_gtest(keel_loop_cycle_counter_test SOURCES cycle_counter_clock_test.cpp LIBS keel::loop
               LABELS unit)
# Wall-clock tests load both cores or measure jitter: RUN_SERIAL keeps ctest -j from
# running them next to each other (or next to anything else).
keel_add_gtest(keel_loop_spsc_test SOURCES spsc_channel_test.cpp LIBS keel::loop Threads::Threads
               LABELS timing RUN_SERIAL)
keel_add_gtest(keel_loop_realtime_test SOURCES loop_realtime_test.cpp LIBS keel::loop
               Threads::Threads LABELS timing RUN_SERIAL)
keel_add_gtest(keel_loop_alloc_test SOURCES loop_alloc_test.cpp LIBS keel::loop Threads::Threads
               ALLOC_ONLY LABELS unit)
keel_add_gtest(keel_loop_rt_setup_test SOURCES rt_setup_test.cpp LIBS keel::loop Threads::Threads
               LABELS unit)
add_executable(keel_loop_demo keel_loop_demo.cpp)
target_link_libraries(keel_loop_demo PRIVATE keel::loop Threads::Threads keel_cli_number)

add_executable(keel_loop_bench loop_bench.cpp)
target_link_libraries(keel_loop_bench PRIVATE keel::loop benchmark::benchmark)

# Deterministic instruction-count gate (callgrind, env -i): worst tick of each kind and a tick
# forced to the QP iteration cap against instruction_budgets.txt (+5 % fails), and the derived
# worst-case bound (tick_count.cpp). Budgets are only ever lowered.
if(TARGET keel_g1 AND TARGET keel_qp)
  add_executable(keel_g1_tick_count tick_count.cpp)
  target_link_libraries(keel_g1_tick_count PRIVATE keel::g1 keel::qp keel::firmware keel::deterministic keel::test_controllers)
  find_program(KEEL_VALGRIND valgrind)
  # Not in the sanitizer build: valgrind cannot run ASan binaries, and instrumented code's
  # instruction counts are not the product's.
  if(KEEL_VALGRIND AND NOT KEEL_SANITIZE)
    keel_arch_isa(_isa)  # the budget column: avx2 or baseline (KEEL_ARCH_FLAGS, cmake/KeelRobot.cmake)
    add_test(NAME keel_timing_instruction_budgets
             COMMAND keel_g1_tick_count gate ${CMAKE_CURRENT_SOURCE_DIR}/instruction_budgets.txt
                     ${CMAKE_CURRENT_BINARY_DIR}/callgrind ${_isa})
    set_tests_properties(keel_timing_instruction_budgets PROPERTIES LABELS "timing;budget" TIMEOUT 900)
  endif()
endif()

# The two-core run (two_core_run.cpp): the controller loop at 1 kHz on one core for 60 s, fed
# from a keel-sim closed-loop recording by a thread on the other core, through SPSC channels.
# The recording is made at test time (fixture keel_timing_record, ~8 MB in the build tree; not
# committed): keel-sim single_leg (hold 1.5 s) with a pelvis push of 30 % of the LIP bound at
# 0.25 s: stand, push, weight shift, lift-off ramp, single support, touch-down ramp, shift back.
if(TARGET keel_g1 AND TARGET keel_qp AND TARGET keel-sim)
  add_executable(keel_g1_two_core_run two_core_run.cpp)
  if(NOT KEEL_SANITIZE)  # the counting malloc replacement conflicts with ASan (gates skipped there)
    target_sources(keel_g1_two_core_run PRIVATE ${KEEL_HOST_TESTS_DIR}/common/alloc_replace.cpp)
  endif()
  target_link_libraries(keel_g1_two_core_run PRIVATE keel_test_support keel::g1 keel::qp keel::test_controllers keel::loop
                        keel::deterministic Threads::Threads)
  set(KEEL_G1_RECORDING ${CMAKE_CURRENT_BINARY_DIR}/g1_closed_loop.rec)
  add_test(NAME keel_timing_record
           COMMAND ${CMAKE_COMMAND} -DKEEL_SIM=$<TARGET_FILE:keel-sim> -DOUT=${KEEL_G1_RECORDING}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/record_fixture.cmake)
  set_tests_properties(keel_timing_record PROPERTIES LABELS "timing" TIMEOUT 600
                       FIXTURES_SETUP keel_g1_recording)
  set(KEEL_TWO_CORE_SECONDS 60 CACHE STRING "Length of the two-core run test [s]")
  add_test(NAME keel_timing_two_core_run
           COMMAND keel_g1_two_core_run ${KEEL_G1_RECORDING} ${KEEL_TWO_CORE_SECONDS}
                   ${CMAKE_CURRENT_BINARY_DIR}/two_core_log.bin)
  set_tests_properties(keel_timing_two_core_run PROPERTIES LABELS "timing" TIMEOUT 600 RUN_SERIAL TRUE
                       FIXTURES_REQUIRED keel_g1_recording)
  # The same loop with every tick at the QP's iteration cap (mode capped: the worst-case tick of
  # the deadline bound, in the loop): 5 s, its own gates (two_core_run.cpp). Not in the sanitizer
  # tree: an instrumented tick at the cap takes most of the period, and its timing is not the
  # product's (the capped path itself runs there in G1Stance.QpFallbackOnIterationCapAndInfeasibility).
  if(NOT KEEL_SANITIZE)
    add_test(NAME keel_timing_two_core_run_capped
             COMMAND keel_g1_two_core_run ${KEEL_G1_RECORDING} 5 ${CMAKE_CURRENT_BINARY_DIR}/two_core_log_capped.bin 0
                     capped)
    set_tests_properties(keel_timing_two_core_run_capped PROPERTIES LABELS "timing" TIMEOUT 300 RUN_SERIAL TRUE
                         FIXTURES_REQUIRED keel_g1_recording)
  endif()
endif()

