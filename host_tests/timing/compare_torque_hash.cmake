# Compares the torque hash of two builds of keel_g1_torque_hash (torque_hash_main.cpp): the host
# binary, and another build's binary — a cross binary run under an emulator, or the sanitizer
# build's (EMULATOR empty). Every "hash" and "tau_*" line must be identical (bitwise: the lines
# carry the IEEE-754 bit patterns).
#   cmake -DHOST=<host binary> -DTARGET=<other binary> [-DEMULATOR="qemu-aarch64;-L;/usr/aarch64-linux-gnu"]
#         -P compare_torque_hash.cmake
# Used by the CTest keel_timing_torque_hash_vs_host (KEEL_HOST_TORQUE_HASH; `./keel cross` sets
# it for aarch64, `./keel test` for build-asan), by the host CTest keel_timing_torque_hash_aarch64
# (KEEL_AARCH64_BUILD_DIR), and callable by hand after both builds.
if(NOT EXISTS "${HOST}")
  message(FATAL_ERROR "host binary ${HOST} not found: build it first "
                      "(cmake --build <host build> --target keel_g1_torque_hash)")
endif()
if(NOT EXISTS "${TARGET}")
  message(FATAL_ERROR "binary ${TARGET} not found: build it first "
                      "(cmake --build <that build> --target keel_g1_torque_hash)")
endif()
if(NOT DEFINED EMULATOR)
  set(EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
endif()
execute_process(COMMAND ${HOST} OUTPUT_VARIABLE host_out RESULT_VARIABLE host_rc)
execute_process(COMMAND ${EMULATOR} ${TARGET} OUTPUT_VARIABLE target_out RESULT_VARIABLE target_rc)
message("host (${HOST}), exit ${host_rc}:\n${host_out}")
message("target (${EMULATOR} ${TARGET}), exit ${target_rc}:\n${target_out}")
if(NOT host_rc EQUAL 0 OR NOT target_rc EQUAL 0)
  message(FATAL_ERROR "a run failed (exit codes ${host_rc}, ${target_rc})")
endif()
string(REGEX MATCHALL "(hash|tau_first|ticks)[^\n]*" host_lines "${host_out}")
string(REGEX MATCHALL "(hash|tau_first|ticks)[^\n]*" target_lines "${target_out}")
list(LENGTH host_lines n)
if(n LESS 3)
  message(FATAL_ERROR "no hash lines in the host output")
endif()
if(NOT host_lines STREQUAL target_lines)
  message(FATAL_ERROR "x86-64 and the cross build differ")
endif()
string(REGEX MATCH "hash 0x[0-9a-f]+" h "${host_out}")
message("identical: ${h} on both")
