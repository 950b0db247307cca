# Runs CMD (a ;-list) and passes when its exit code is RC and its stderr matches RE
# (keel-sim's refusal CTests: "nothing silently ignored").
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "${RC}")
  message(FATAL_ERROR "exit code ${rc}, expected ${RC}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT err MATCHES "${RE}")
  message(FATAL_ERROR "stderr does not match '${RE}':\n${err}")
endif()
message(STATUS "refused as expected (exit ${rc}): ${err}")
