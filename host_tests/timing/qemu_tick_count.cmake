# Target keel_aarch64_tick_count (CMakeLists.txt): the measure run of keel_g1_tick_count under
# the emulator with the keel_qemu_insn plugin, then its report (counts, bound, ratios to the
# host's budgets). -DEMULATOR=<list> -DPLUGIN=<.so> -DPROGRAM=<exe> -DBUDGETS=<file> -DDIR=<dir>
file(MAKE_DIRECTORY ${DIR})
file(REMOVE ${DIR}/marks.txt ${DIR}/measure.txt)
execute_process(COMMAND ${EMULATOR} -plugin ${PLUGIN},out=${DIR}/marks.txt ${PROGRAM} measure
                OUTPUT_FILE ${DIR}/measure.txt RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "measure run failed (${rc}); output in ${DIR}/measure.txt")
endif()
execute_process(COMMAND ${EMULATOR} ${PROGRAM} report ${DIR}/measure.txt ${DIR}/marks.txt ${BUDGETS} aarch64
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "report failed (${rc})")
endif()
