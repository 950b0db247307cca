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
               ALLOC_COUNTER LABELS unit)
keel_add_gtest(keel_loop_rt_setup_test SOURCES rt_setup_test.cpp LIBS keel::loop Threads::Threads
               LABELS unit)
add_executable(keel_loop_demo keel_loop_demo.cpp)
target_link_libraries(keel_loop_demo PRIVATE keel::loop Threads::Threads)

add_executable(keel_loop_bench loop_bench.cpp)
target_link_libraries(keel_loop_bench PRIVATE keel::loop benchmark::benchmark)
