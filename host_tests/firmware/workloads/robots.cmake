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

if(TARGET keel_qp AND EXISTS ${KEEL_QP_FIXTURES_DIR}/wbcA_traj.bin)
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
if(TARGET keel_tron1)
  keel_add_replay_image(tron1 SOURCES workloads/tron1_image.cpp LIBS keel::tron1)
endif()
