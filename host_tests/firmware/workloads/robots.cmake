# Images that need the controller's parts; each is added once its code is in the tree.
#
# keel_embed_qp_fixtures(<name> FAMILY <wbcA_traj> COUNT <k>) -> ${name}_SOURCE, a generated .cpp
function(keel_embed_qp_fixtures name)
  cmake_parse_arguments(E "" "FAMILY;COUNT" "" ${ARGN})
  set(inst ${KEEL_QP_FIXTURES_DIR}/${E_FAMILY}.bin)
  set(refs ${KEEL_QP_FIXTURES_DIR}/${E_FAMILY}_ref.bin)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/fixtures/${name}.cpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DINSTANCES=${inst} -DREFS=${refs} -DCOUNT=${E_COUNT} -DNAME=${name}
            -DOUT=${out} -P ${KEEL_CMAKE_SCRIPTS_DIR}/embed_qp_fixtures.cmake
    DEPENDS ${inst} ${refs} ${KEEL_CMAKE_SCRIPTS_DIR}/embed_qp_fixtures.cmake
    COMMENT "Embedding ${E_COUNT} QP fixtures of ${E_FAMILY}" VERBATIM)
  set(${name}_SOURCE ${out} PARENT_SCOPE)
endfunction()

if(TARGET keel_qp AND EXISTS ${KEEL_QP_FIXTURES_DIR}/wbcA_traj.bin AND NOT KEEL_FIRMWARE_FLOAT_ONLY)
  # Six consecutive ticks of the `traj` family: one cold start, then warm starts.
  keel_embed_qp_fixtures(wbcA_traj FAMILY wbcA_traj COUNT 6)
  keel_add_replay_image(qp SOURCES workloads/qp_image.cpp workloads/qp_fixtures.cpp ${wbcA_traj_SOURCE}
                        LIBS keel::qp)
endif()

# Robot images: generated dynamics (and, for the G1, the QP fixtures).
if(TARGET keel_g1 AND TARGET keel_qp AND DEFINED wbcA_traj_SOURCE)
  keel_add_replay_image(g1 SOURCES workloads/g1_image.cpp workloads/qp_fixtures.cpp ${wbcA_traj_SOURCE}
                        LIBS keel::g1 keel::qp)
endif()
if(TARGET keel_tron1 AND NOT KEEL_FIRMWARE_FLOAT_ONLY)
  keel_add_replay_image(tron1 SOURCES workloads/tron1_image.cpp LIBS keel::tron1)
endif()

# Controller-tick images: full keel::wbc::Controller ticks on states recorded in the Simbody
# closed loop (recorded/<robot>_ticks.hpp, keel-record-ticks; workloads/wbc_ticks.hpp), in double
# (<robot>_wbc) and in float (<robot>_wbc_f32, the single-precision build for MCUs without a
# double FPU; README "Single precision"). KEEL_FIRMWARE_FLOAT_ONLY (the cortex-m7 toolchain with
# KEEL_M7_FPU=sp) builds only the float images.
#   tau tolerance against the recorder's double torques [N·m]: double 1e-6 (same code, other
#   compiler flags and a cold first solve); float: KEEL_WBC_F32_TAU_TOL_<robot>.
#   The float images: TRON1 and G1 (KEEL_FIRMWARE_WITH_F32_WBC, KEEL_FIRMWARE_WITH_G1_F32_WBC).
#   The G1 float controller solves the lift-off ramp and single support since the held contact
#   points' force columns leave the coupling rows (wbc/constraints/held_forces.hpp; before, 144 of
#   the 200 ramp/single-support ticks failed). `./keel test` builds the float images on the host
#   and on the single-precision M7 (build-m7sp), not on aarch64 and the double-FPU M7 (CI time).
# M7 comparison with the host: `close` lines within CLOSE_ULPS (the generated dynamics call
# newlib's sin/cos, 1 ulp off glibc on a few % of the angles, and the QP propagates that).
option(KEEL_FIRMWARE_WITH_F32_WBC "Build the float controller-tick images that pass (TRON1)" ON)
option(KEEL_FIRMWARE_WITH_G1_F32_WBC "Also build the G1 float controller-tick image" ON)
# Float against the recorder's double torques: TRON1 measured 9.8e-5 N·m (max |τ| 14.1 N·m, so
# 7e-6 relative, ≈ 58 ε_float); 1e-3 N·m is the float controller's torque_tolerance
# (wbc_schedule::floatSettings).
set(KEEL_WBC_F32_TAU_TOL_tron1 1e-3)
# G1: 2¹³·ε_float·max|τ| = 9.8e-4 · 33.9 N·m ≈ 0.03 N·m, the float solver's design resolution
# (solver.hpp, Tolerances; max|τ| of the recorded window); measured 1.46e-3 N·m (6.8e-5 relative).
set(KEEL_WBC_F32_TAU_TOL_g1 0.03)
set(_keel_recorded ${CMAKE_CURRENT_SOURCE_DIR}/recorded)
foreach(robot g1 tron1)
  if(TARGET keel_${robot} AND TARGET keel_qp AND EXISTS ${_keel_recorded}/${robot}_ticks.hpp)
    if(NOT KEEL_FIRMWARE_FLOAT_ONLY)
      keel_add_replay_image(${robot}_wbc SOURCES workloads/${robot}_wbc_image.cpp LIBS keel::${robot} keel::qp
                            STRICT_ON_LINUX CLOSE_ULPS ${KEEL_WBC_CLOSE_ULPS})
      target_include_directories(keel-replay-${robot}_wbc PRIVATE ${_keel_recorded})
    endif()
    if(KEEL_FIRMWARE_WITH_F32_WBC AND (NOT robot STREQUAL "g1" OR KEEL_FIRMWARE_WITH_G1_F32_WBC))
      keel_add_replay_image(${robot}_wbc_f32 SOURCES workloads/${robot}_wbc_image.cpp LIBS keel::${robot} keel::qp
                            STRICT_ON_LINUX CLOSE_ULPS ${KEEL_WBC_F32_CLOSE_ULPS})
      target_include_directories(keel-replay-${robot}_wbc_f32 PRIVATE ${_keel_recorded})
      target_compile_definitions(keel-replay-${robot}_wbc_f32 PRIVATE KEEL_WBC_SCALAR=float
                                 KEEL_WBC_TAU_TOL=${KEEL_WBC_F32_TAU_TOL_${robot}})
    endif()
  endif()
endforeach()
