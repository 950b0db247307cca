# CTest fixture keel_timing_record: records the keel-sim closed loop that the two-core run
# replays (two_core_run.cpp). keel-sim's exit code reports the scenario's pass criteria (the
# single_leg criteria are not met yet, host_tests/sim/README.md); the recording is valid when
# the run survived, which is what this checks.
#   cmake -DKEEL_SIM=<keel-sim> -DOUT=<file> -P record_fixture.cmake
execute_process(
  COMMAND ${KEEL_SIM} --robot g1 --scenario single_leg --set hold=1.5 --set push=1 --set push_time=0.25
          --set fraction=0.3 --set dir=0 --set record=${OUT}
  OUTPUT_VARIABLE out RESULT_VARIABLE rc)
message("${out}")
if(NOT out MATCHES "\"survived\":true")
  message(FATAL_ERROR "keel-sim did not survive the recorded scenario (exit ${rc})")
endif()
if(NOT EXISTS ${OUT})
  message(FATAL_ERROR "no recording written to ${OUT}")
endif()
file(SIZE ${OUT} size)
message("recording ${OUT}: ${size} bytes")
