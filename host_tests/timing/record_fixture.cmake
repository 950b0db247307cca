# CTest fixture keel_timing_record: records the keel-sim closed loop that the two-core run
# replays (two_core_run.cpp). keel-sim's exit code reports the scenario's pass criteria (a push
# during single support is outside them); the recording is valid when the run survived, which is
# what this checks. The controller configuration must be g1_workload.hpp's configureG1(): the
# single_leg configuration before 0da9f5e, so w_share=0 (no load-shared tangential term) and
# w_leg_posture=1 (keel-sim's single_leg now defaults to 1e-3 and 0.3; the replay checks the
# match bit for bit). The touch-down search is part of the references, which are recorded.
#   cmake -DKEEL_SIM=<keel-sim> -DOUT=<file> -P record_fixture.cmake
execute_process(
  COMMAND ${KEEL_SIM} --robot g1 --scenario single_leg --set hold=1.5 --set push=1 --set push_time=0.25
          --set fraction=0.3 --set dir=0 --set w_share=0 --set w_leg_posture=1 --set record=${OUT}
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
