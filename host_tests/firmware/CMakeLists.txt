# host_tests/firmware/ — Keel firmware images: a replay harness + a compiled-in workload per image, built
# for the host, aarch64 Linux and bare-metal Cortex-M7 from the same sources.
#
# Per image <name> (target keel-replay-<name>):
#   keel.firmware.<name>.run       runs it (natively, under qemu-aarch64, or qemu-system-arm) and
#                                  requires `status 0` and exit status 0
#   keel.firmware.<name>.symbols   no exception / unwinder / typeinfo / allocator symbol (nm)
#   keel.firmware.<name>.vs_host   (cross builds) the `value` and `hash` lines equal the host's
# plus the negative tests that show the no-heap link and the symbol check can fail.
include(KeelFirmware)

if(KEEL_TARGET_PLATFORM STREQUAL "cortex_m7")
  set(_keel_platform_dir cortex_m7)
else()
  set(_keel_platform_dir hosted)
endif()
add_subdirectory(${PROJECT_SOURCE_DIR}/firmware_lib/platform/${_keel_platform_dir}
                 ${CMAKE_CURRENT_BINARY_DIR}/platform)
set(KEEL_PLATFORM_LABEL "${KEEL_TARGET_PLATFORM}-${CMAKE_SYSTEM_PROCESSOR}")

add_library(keel_replay_harness STATIC harness/replay.cpp harness/format.cpp)
target_include_directories(keel_replay_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/harness)
target_compile_definitions(keel_replay_harness PRIVATE KEEL_PLATFORM_NAME="${KEEL_PLATFORM_LABEL}")
target_link_libraries(keel_replay_harness PUBLIC keel::firmware keel::firmware_flags keel::platform)

# The host build of the same images, the reference for the cross-target comparison: an existing
# host build's image folder (KEEL_HOST_REFERENCE_BIN_DIR, e.g. <host build>/firmware: `./keel test`
# passes its own, so the images are not compiled twice), or else a host sub-build here.
set(KEEL_HOST_REFERENCE_BIN_DIR "" CACHE PATH
    "Cross builds: folder of already built host images (keel-replay-*) to compare with (empty: build them)")
if(CMAKE_CROSSCOMPILING AND KEEL_FIRMWARE_COMPARE_WITH_HOST AND KEEL_HOST_REFERENCE_BIN_DIR)
  set(KEEL_HOST_REFERENCE_IMAGES ${KEEL_HOST_REFERENCE_BIN_DIR})
elseif(CMAKE_CROSSCOMPILING AND KEEL_FIRMWARE_COMPARE_WITH_HOST)
  include(ExternalProject)
  set(_ref_jobs)
  if(KEEL_HOST_REFERENCE_JOBS)
    set(_ref_jobs --parallel ${KEEL_HOST_REFERENCE_JOBS})
  endif()
  set(KEEL_HOST_REFERENCE_DIR ${CMAKE_BINARY_DIR}/host-reference)
  ExternalProject_Add(keel_host_reference
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${KEEL_HOST_REFERENCE_DIR}
    CMAKE_ARGS -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
               -DCMAKE_C_COMPILER=${KEEL_HOST_C_COMPILER} -DCMAKE_CXX_COMPILER=${KEEL_HOST_CXX_COMPILER}
               -DKEEL_BUILD_CODEGEN=OFF -DKEEL_BUILD_TESTS=OFF -DKEEL_BUILD_TARGET_TESTS=OFF
               -DKEEL_MODELS_DIR=${KEEL_MODELS_DIR} -DKEEL_QP_FIXTURES_DIR=${KEEL_QP_FIXTURES_DIR}
    BUILD_COMMAND ${CMAKE_COMMAND} --build <BINARY_DIR> --target keel_firmware_images ${_ref_jobs}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON)
  set(KEEL_HOST_REFERENCE_IMAGES ${KEEL_HOST_REFERENCE_DIR}/firmware)
endif()

add_custom_target(keel_firmware_images)
set(KEEL_FIRMWARE_IMAGES "" CACHE INTERNAL "")

# keel_add_replay_image(<name> SOURCES <workload.cpp>... [LIBS <targets>...] [STRICT_ON_LINUX]
#                       [CLOSE_ULPS <n>])
#   STRICT_ON_LINUX: on aarch64 Linux (same glibc as the host) the `info` hashes are compared too.
#   CLOSE_ULPS: tolerance of the image's `close` lines (default 4096 ulp).
function(keel_add_replay_image name)
  cmake_parse_arguments(I "STRICT_ON_LINUX" "CLOSE_ULPS" "SOURCES;LIBS" ${ARGN})
  set(exe keel-replay-${name})
  add_executable(${exe} harness/main.cpp ${I_SOURCES})
  target_compile_definitions(${exe} PRIVATE KEEL_REPLAY_IMAGE="${name}")
  target_link_libraries(${exe} PRIVATE keel_replay_harness ${I_LIBS})
  keel_forbid_heap(${exe})
  if(KEEL_TARGET_PLATFORM STREQUAL "cortex_m7")
    target_link_options(${exe} PRIVATE LINKER:-Map=$<TARGET_FILE:${exe}>.map)
  endif()
  add_dependencies(keel_firmware_images ${exe})
  set(KEEL_FIRMWARE_IMAGES ${KEEL_FIRMWARE_IMAGES} ${exe} CACHE INTERNAL "")

  add_test(NAME keel.firmware.${name}.run COMMAND ${exe})
  set_tests_properties(keel.firmware.${name}.run PROPERTIES
    LABELS "firmware" PASS_REGULAR_EXPRESSION "\nstatus 0\n" TIMEOUT 600)
  keel_add_symbol_check(keel.firmware.${name}.symbols FILES $<TARGET_FILE:${exe}>)
  if(KEEL_TARGET_PLATFORM STREQUAL "cortex_m7")
    add_test(NAME keel.firmware.${name}.reset_handler_no_fp
      COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP} -DIMAGE=$<TARGET_FILE:${exe}>
              -P ${KEEL_CMAKE_SCRIPTS_DIR}/check_reset_no_fp.cmake)
    set_tests_properties(keel.firmware.${name}.reset_handler_no_fp PROPERTIES LABELS "firmware")
  endif()

  if(KEEL_HOST_REFERENCE_IMAGES)
    if(TARGET keel_host_reference)
      add_dependencies(${exe} keel_host_reference)
    endif()
    get_target_property(_emu ${exe} CROSSCOMPILING_EMULATOR)
    if(NOT _emu)
      set(_emu ${CMAKE_CROSSCOMPILING_EMULATOR})
    endif()
    set(_cmp_opts)
    if(I_STRICT_ON_LINUX AND KEEL_TARGET_PLATFORM STREQUAL "linux")
      list(APPEND _cmp_opts -DSTRICT_INFO=ON)
    endif()
    if(I_CLOSE_ULPS)
      list(APPEND _cmp_opts -DCLOSE_ULPS=${I_CLOSE_ULPS})
    endif()
    add_test(NAME keel.firmware.${name}.vs_host
      COMMAND ${CMAKE_COMMAND} "-DTARGET_CMD=${_emu};$<TARGET_FILE:${exe}>"
              -DHOST_CMD=${KEEL_HOST_REFERENCE_IMAGES}/${exe} ${_cmp_opts}
              -P ${KEEL_CMAKE_SCRIPTS_DIR}/compare_replay.cmake)
    set_tests_properties(keel.firmware.${name}.vs_host PROPERTIES LABELS "firmware" TIMEOUT 900)
    if(name STREQUAL "smoke" AND KEEL_TARGET_PLATFORM STREQUAL "cortex_m7")
      # Negative test of the comparison itself: newlib's sin/cos/atan2 differ from glibc's by
      # 1 ulp on a few of the 2048 libm outputs; compared strictly, that must be reported.
      add_test(NAME keel.firmware.negative.vs_host_detects_one_ulp
        COMMAND ${CMAKE_COMMAND} "-DTARGET_CMD=${_emu};$<TARGET_FILE:${exe}>"
                -DHOST_CMD=${KEEL_HOST_REFERENCE_IMAGES}/${exe} -DSTRICT_INFO=ON
                -P ${KEEL_CMAKE_SCRIPTS_DIR}/compare_replay.cmake)
      set_tests_properties(keel.firmware.negative.vs_host_detects_one_ulp PROPERTIES
        LABELS "firmware" TIMEOUT 900 PASS_REGULAR_EXPRESSION "DIFFERS\n  target: info libm")
    endif()
  endif()
endfunction()

keel_add_replay_image(smoke SOURCES workloads/smoke.cpp)

# Cross-target tolerance of the controller-tick images' `close` lines (wbc_ticks.hpp), measured on
# the M7 (README): double and float.
set(KEEL_WBC_CLOSE_ULPS 4096 CACHE STRING "close-line tolerance of the <robot>_wbc images [ulp]")
set(KEEL_WBC_F32_CLOSE_ULPS 4096 CACHE STRING "close-line tolerance of the <robot>_wbc_f32 images [ulp of a double]")
option(KEEL_FIRMWARE_FLOAT_ONLY "Build only the single-precision firmware images (and smoke)" OFF)

# Robot images: the generated dynamics and the QP solver, when their code is in the tree.
include(${CMAKE_CURRENT_SOURCE_DIR}/workloads/robots.cmake OPTIONAL)

add_subdirectory(negative)


# Size / stack / cost report of every image: `cmake --build <dir> --target keel_firmware_report`
# (writes <dir>/firmware_report.txt; method in cmake/scripts/firmware_report.cmake).
string(REGEX REPLACE "nm$" "size" KEEL_SIZE_TOOL "${CMAKE_NM}")
set(_keel_image_files)
foreach(exe IN LISTS KEEL_FIRMWARE_IMAGES)
  list(APPEND _keel_image_files $<TARGET_FILE:${exe}>)
endforeach()
set(_keel_report_emulator)
if(KEEL_TARGET_PLATFORM STREQUAL "cortex_m7")
  string(REPLACE ";" "|" _keel_report_emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
endif()
add_custom_target(keel_firmware_report
  COMMAND ${CMAKE_COMMAND} "-DIMAGES=${_keel_image_files}" -DNM=${CMAKE_NM} -DSIZE=${KEEL_SIZE_TOOL}
          -DOBJDUMP=${CMAKE_OBJDUMP} -DCI_ROOT=${CMAKE_BINARY_DIR} -DEMULATOR=${_keel_report_emulator}
          -DOUT=${CMAKE_BINARY_DIR}/firmware_report.txt -P ${KEEL_CMAKE_SCRIPTS_DIR}/firmware_report.cmake
  DEPENDS keel_firmware_images VERBATIM)
