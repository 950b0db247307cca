# The simulated plant (Simbody): keel_sim_plant, and its tests.
add_library(keel_sim_plant STATIC src/plant.cpp src/robot_presets.cpp)
target_include_directories(keel_sim_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(keel_sim_plant PUBLIC keel_simbody_ref)
target_compile_definitions(keel_sim_plant PRIVATE KEEL_MODELS_DIR="${KEEL_MODELS_DIR}")
# The plant's armature and joint order come from the controller's generated models.
foreach(robot g1 tron1)
  if(TARGET keel_${robot})
    target_link_libraries(keel_sim_plant PRIVATE keel_${robot})
  endif()
endforeach()

keel_add_gtest(keel_sim_plant_test
  SOURCES test/plant_drop_test.cpp
  LIBS keel_sim_plant
  LABELS sim)

# keel-sim: the G1 whole-body controller closing the loop on the plant (scenarios.hpp).
if(TARGET keel_g1 AND TARGET keel_qp)
  add_executable(keel-sim src/keel_sim_main.cpp src/scenarios.cpp src/faults.cpp)
  target_link_libraries(keel-sim PRIVATE keel_sim_plant keel::g1 keel::qp keel::firmware keel::test_controllers
                                         Threads::Threads)
  # --set record=FILE writes the two-core replay's input (host_tests/timing/g1_workload.hpp)
  target_include_directories(keel-sim PRIVATE ${KEEL_HOST_TESTS_DIR}/timing)
  # --robot tron1: the gait layer's point-foot scenarios (tron1_scenarios.hpp)
  if(TARGET keel_tron1)
    target_sources(keel-sim PRIVATE src/tron1_scenarios.cpp src/g1_gait_scenario.cpp)
    target_link_libraries(keel-sim PRIVATE keel::tron1)
    target_compile_definitions(keel-sim PRIVATE KEEL_SIM_HAVE_TRON1=1)
  endif()
endif()

# Closed-loop scenarios with the issue-4 pass criteria (keel-sim exits 0 only when all hold).
# CI budget: the full 10 s stand; the other scenarios use the shorter runs noted per test.
if(TARGET keel-sim)
  function(keel_sim_test name)
    add_test(NAME keel_sim_${name} COMMAND keel-sim --robot g1 ${ARGN})
    set_tests_properties(keel_sim_${name} PROPERTIES LABELS sim TIMEOUT 300)
  endfunction()
  keel_sim_test(stand --scenario stand)
  # Nothing silently ignored: a misspelt key, a key of another scenario, a value that is no number.
  function(keel_sim_refusal name re)
    add_test(NAME keel_sim_rejects_${name}
             COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:keel-sim>;--robot;g1;${ARGN}" -DRC=2 "-DRE=${re}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
    set_tests_properties(keel_sim_rejects_${name} PROPERTIES LABELS sim TIMEOUT 120)
  endfunction()
  keel_sim_refusal(misspelt_key "--set pus_steps was not used" --scenario;stand;--set;duration=0.05;--set;pus_steps=3)
  keel_sim_refusal(key_of_another_scenario "--set reach was not used"
                   --scenario;push;--set;duration=0.05;--set;reach=0.2)
  keel_sim_refusal(non_numeric_value "--set duration=abc: not a finite number" --scenario;stand;--set;duration=abc)
  keel_sim_refusal(qp_cap_not_integer "--set qp_max_iter=2.5: not an integer in \\[0, 500\\]"
                   --scenario;stand;--set;duration=0.05;--set;qp_max_iter=2.5)
  keel_sim_refusal(qp_cap_too_large "--set qp_max_iter=501: not an integer in \\[0, 500\\]"
                   --scenario;stand;--set;duration=0.05;--set;qp_max_iter=501)
  # 3 s runs, push of 80% of the LIP bound at t = 1 s, every 45 degrees, all with the push
  # defaults (contact estimator, feet-flat tasks, CoM k_p 40 / k_d 12, pelvis orientation w 100;
  # README). The forward diagonals 45 and 315 used to need the stance settings (1-2 QP failures
  # when sole points re-attached at landing with their caps at 0); since the held points' force
  # columns leave the coupling rows (wbc/constraints/held_forces.hpp) they pass with the defaults.
  foreach(dir 0 45 90 135 180 225 270 315)
    keel_sim_test(push_${dir} --scenario push --set dir=${dir} --set fraction=0.8)
  endforeach()
  # The QP iteration cap (--set qp_max_iter; the controller's default is 50, from the 1 ms
  # deadline: wbc/controller.hpp kControllerQpIterationCap). With the cap at 5 (the 80 % pushes
  # need up to 25 GI iterations in a tick, 33 with the float controller) 65-79 ticks per push stop
  # at the cap and take the fallback; the next tick's QP is warm-started from the capped solve's
  # best working set, so the search continues. The robot must survive with no violation on the
  # other ticks, and every fallback tick must be a capped one (2026-12-18: all 16 pushes, double
  # and float, 8 directions, survive at caps 5, 10, 15, 20; host_tests/sim/README.md "QP iteration
  # cap"). keel-sim exits 1 (its push criteria allow no fallback tick); the JSON is checked instead.
  foreach(dir 135 315)
    add_test(NAME keel_sim_push_${dir}_qp_cap_5
             COMMAND ${CMAKE_COMMAND}
                     "-DCMD=$<TARGET_FILE:keel-sim>;--robot;g1;--scenario;push;--set;dir=${dir};--set;fraction=0.8;--set;qp_max_iter=5"
                     -DRC=1
                     "-DCHECKS=survived;EQ;true;violations.torque;EQ;0;violations.friction;EQ;0;violations.unilateral;EQ;0;violations.cop;EQ;0;violations.clamped;EQ;0;qp_iterations.max;LE;5;qp_iterations.capped_ticks;GE;20;fallback_ticks;EQ;@qp_iterations.capped_ticks"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_json.cmake)
    set_tests_properties(keel_sim_push_${dir}_qp_cap_5 PROPERTIES LABELS sim TIMEOUT 300)
  endforeach()
  # Single precision closing the loop (--set precision=float, keel_sim/precision_mirror.hpp): the
  # float G1 controller drives the plant, a double one runs as the scenario's brain and shadow.
  # Stand (10 s) and all eight pushes pass the double criteria with float row tolerances. (The
  # diagonal pushes had 3-7 fallback ticks, the float QP cycling between two near-twin rows to its
  # iteration cap, until the solver stopped re-solving a working set it had re-solved before:
  # qp/solver_impl.hpp, README "Single precision".)
  keel_sim_test(float_stand --scenario stand --set precision=float)
  foreach(dir 0 45 90 135 180 225 270 315)
    keel_sim_test(float_push_${dir} --scenario push --set dir=${dir} --set fraction=0.8 --set precision=float)
  endforeach()
  # 5 s: 2.25 periods of the 0.5 Hz +-8 cm pelvis-height sinusoid.
  keel_sim_test(squat --scenario squat)
  # 4 s: both hands 20 cm ahead (1.5 s min-jerk from t = 0.5 s), error measured from t = 2.5 s.
  keel_sim_test(hand_reach --scenario hand_reach)
  # Weight shift, right foot 5 cm up, 5 s hold, down, shift back (11.9 s); and the 1 Hz 5 cm
  # swing-foot circle in single support (3 s hold, 9.9 s): issue 4's criteria (README).
  keel_sim_test(single_leg --scenario single_leg)
  keel_sim_test(swing_circle --scenario swing_circle)
  # 3 s: plant torso +10 %, 50 % LIP-bound push at t = 1 s, forward / left / backward.
  foreach(dir 0 90 180)
    keel_sim_test(mismatch_${dir} --scenario mismatch --set dir=${dir})
  endforeach()

  # Issue 7: other formulations, registered only where they pass (README "Formulations").
  # momentum-based: stand (2 s, ~1.5 s CPU) and squat (5 s, ~6 s CPU).
  keel_sim_test(momentum_stand --scenario stand --formulation momentum --set duration=2)
  keel_sim_test(momentum_squat --scenario squat --formulation momentum)
  # single_leg with the load-shared term on the cone-edge intensities (momentum_policy.hpp;
  # without it the feet slip 3.0 mm), 1 s hold: ~6 s CPU.
  keel_sim_test(momentum_single_leg --scenario single_leg --formulation momentum --set hold=1)
  # hierarchical QP, WBIC, WBLC (with their contact damping, formulations/task_stack.hpp): stand
  # (2 s; ~2.9 / 2.1 / 2.6 s CPU) and squat (3 s: one full period of the sinusoid from t = 0.5 s;
  # ~5.5 / 2.3 / 2.9 s CPU; all six ~18 s CPU).
  foreach(f hqp wbic wblc)
    keel_sim_test(${f}_stand --scenario stand --formulation ${f} --set duration=2)
    keel_sim_test(${f}_squat --scenario squat --formulation ${f} --set duration=3)
    # single_leg with the swing foot's points unloaded freely before lift-off (the scenario's
    # f_min_swing is 0 for these three: 5 N per point asks for 20 N on the right foot with the CoM
    # over the left sole, and the strict priorities then tilt the torso ~20 deg and the feet slip,
    # README) and a 1 s hold (default 5 s): ~15 / 10 / 10 s CPU (the plant dominates in single support).
    keel_sim_test(${f}_single_leg --scenario single_leg --formulation ${f} --set hold=1)
  endforeach()

  # Issue 7, TRON1 point-foot stepping (gait layer, tron1_scenarios.cpp; README "TRON1"): keel-sim
  # exits 0 only when the scenario's criteria hold (no fall, base height within 30 mm, step-averaged
  # velocity error <= 0.1 m/s, heading error <= 5 deg at the end of the turn, no violations or
  # fallback). Simulated 20 / 8 / 9 / 6 / 6 s, CPU ~20 / 8 / 9 / 4.5 / 4.5 s uncontended.
  if(TARGET keel_tron1)
    function(keel_sim_tron1_test name)
      add_test(NAME keel_sim_tron1_${name} COMMAND keel-sim --robot tron1 ${ARGN})
      set_tests_properties(keel_sim_tron1_${name} PROPERTIES LABELS sim TIMEOUT 300)
    endfunction()
    keel_sim_tron1_test(step_in_place --scenario step_in_place)
    keel_sim_tron1_test(walk --scenario walk)
    keel_sim_tron1_test(turn --scenario turn)
    # 30 N for 0.1 s (3 N s) at t = 3 s, left and right (passes at all 16 phases of a stride sampled
    # every 40 ms; 35 N fails at 2 of them per direction: README)
    keel_sim_tron1_test(push_left --scenario push --set dir=90)
    keel_sim_tron1_test(push_right --scenario push --set dir=270)
    # The same gait layer stepping the G1 in place (g1_gait_scenario.cpp; flat feet, 0.3 s swings),
    # 10 s, the TRON1's criteria with the pelvis height.
    add_test(NAME keel_sim_g1_step_in_place COMMAND keel-sim --robot g1 --scenario step_in_place)
    set_tests_properties(keel_sim_g1_step_in_place PROPERTIES LABELS sim TIMEOUT 300)
    # The longest sim tests start first in a fresh build tree (no CTest cost data yet, as in CI),
    # instead of at the end of the run with one core idle beside them.
    set_tests_properties(keel_sim_tron1_step_in_place keel_sim_g1_step_in_place PROPERTIES COST 50)
  endif()

  # Fault injection (issue 8, faults.hpp): a 2 s stand (3 s where noted), the fault at t = 1 s;
  # keel-sim exits 0 only when the fault's criteria hold (JSON "criteria" and "fault").
  function(keel_fault_test name)
    add_test(NAME keel_fault_${name} COMMAND keel-sim --robot g1 --scenario stand --set duration=2 ${ARGN})
    set_tests_properties(keel_fault_${name} PROPERTIES LABELS "sim;fault" TIMEOUT 300)
  endfunction()
  foreach(n 1 5 20)  # state frozen n ticks; stale_input beyond max_stale_ticks = 10
    keel_fault_test(dropout_${n} --set fault=dropout --set fault_ticks=${n})
  endforeach()
  keel_fault_test(nan_knee --set fault=nan --set fault_joint=3 --set fault_ticks=5)
  keel_fault_test(inf_ankle_roll --set fault=inf --set fault_joint=5 --set fault_ticks=5)
  keel_fault_test(quat_1pct --set fault=quat --set fault_value=0.01 --set fault_ticks=10)
  keel_fault_test(quat_within_tol --set fault=quat --set fault_value=5e-4 --set fault_ticks=10)
  keel_fault_test(contact_loss --set fault=contact_loss --set fault_value=0.01 --set fault_ticks=50)
  keel_fault_test(torque_half --set fault=torque_half --set fault_value=0.5 --set fault_ticks=500)
  keel_fault_test(friction_03 --set fault=friction --set fault_value=0.3)
  keel_fault_test(noise_delay --set fault=noise_delay)
  keel_fault_test(mass_plus20 --set fault=mass --set fault_value=0.2)
  keel_fault_test(mass_minus20 --set fault=mass --set fault_value=-0.2)
  keel_fault_test(qp_cap_100ms --set fault=qp_cap --set fault_ticks=100)
  # Late contact: single_leg (hold 1 s, 7.3 s simulated, ~15 s CPU) with the right foot held 1 cm
  # above the ground for 50 ms from the scheduled touch-down (faults.hpp).
  add_test(NAME keel_fault_late_contact_50ms COMMAND keel-sim --robot g1 --scenario single_leg --set hold=1
           --set fault=late_contact --set fault_time=5.06 --set fault_value=0.01 --set fault_ticks=50)
  set_tests_properties(keel_fault_late_contact_50ms PROPERTIES LABELS "sim;fault" TIMEOUT 300)

  # Where `./keel test` runs the closed-loop scenarios (README "In CI"). The sanitizer tree runs
  # this subset under ASan + UBSan: every fault injection, the command-line refusals, and one
  # scenario per controller path (G1 weighted QP in stand, push, hand reach, model mismatch,
  # single precision; single_leg, the contact switch, under each of the five formulations; the
  # gait layer on the TRON1). The others carry the label sanitizer_skip: they run in build/, the
  # GCC Release tree with the deterministic flags (the code that ships; 3-4x faster than the
  # clang -O1 sanitizer tree), and the sanitizer tree leaves them out.
  set(sanitized keel_sim_stand keel_sim_push_90 keel_sim_hand_reach keel_sim_mismatch_0 keel_sim_float_push_0
                keel_sim_single_leg keel_sim_hqp_single_leg keel_sim_wbic_single_leg keel_sim_wblc_single_leg
                keel_sim_momentum_single_leg keel_sim_tron1_push_left)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS sanitized)  # a renamed test must not drop out of the subset unnoticed
    if(NOT t IN_LIST tests AND (TARGET keel_tron1 OR NOT t MATCHES "tron1"))
      message(FATAL_ERROR "host_tests/sim: sanitizer subset names ${t}, which is no test")
    endif()
  endforeach()
  foreach(t IN LISTS tests)
    if(t MATCHES "^keel_sim_" AND NOT t MATCHES "^keel_sim_rejects_" AND NOT t IN_LIST sanitized)
      get_test_property(${t} LABELS labels)
      set_tests_properties(${t} PROPERTIES LABELS "${labels};sanitizer_skip")
    endif()
  endforeach()
endif()

# keel-record-ticks: re-records the controller-tick sequences the firmware images replay
# (host_tests/firmware/recorded/*.hpp; run: keel-record-ticks --out host_tests/firmware/recorded).
# A developer tool, not built by default.
if(TARGET keel_g1 AND TARGET keel_tron1 AND TARGET keel_qp)
  add_executable(keel-record-ticks EXCLUDE_FROM_ALL src/record_ticks.cpp)
  target_include_directories(keel-record-ticks PRIVATE ${PROJECT_SOURCE_DIR}/host_tests/firmware/workloads)
  target_link_libraries(keel-record-ticks PRIVATE keel_sim_plant keel::g1 keel::tron1 keel::qp keel::firmware keel::test_controllers)
endif()
