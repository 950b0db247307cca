# Configures, builds and runs the external project twice: through add_subdirectory() of the
# Keel checkout, and through find_package(keel) after cmake --install of the Keel build.
set(urdf ${PROJECT_DIR}/../robots/test_arm.urdf)
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok\n${out}")
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
step("configure (add_subdirectory)" ${CMAKE_COMMAND} -S ${PROJECT_DIR} -B ${WORK_DIR}/sub -G Ninja
     -DCMAKE_BUILD_TYPE=Release -DKEEL_VIA=subdirectory -DKEEL_SOURCE_DIR=${KEEL_SOURCE_DIR}
     -DKEEL_MODELS_DIR=${KEEL_MODELS_DIR} -DTEST_URDF=${urdf})
step("build (add_subdirectory)" ${CMAKE_COMMAND} --build ${WORK_DIR}/sub -j1)
step("run (add_subdirectory)" ${WORK_DIR}/sub/user_main)

step("install Keel" ${CMAKE_COMMAND} --install ${KEEL_BUILD_DIR} --prefix ${WORK_DIR}/prefix)
step("configure (find_package)" ${CMAKE_COMMAND} -S ${PROJECT_DIR} -B ${WORK_DIR}/pkg -G Ninja
     -DCMAKE_BUILD_TYPE=Release -DKEEL_VIA=package -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DTEST_URDF=${urdf})
step("build (find_package)" ${CMAKE_COMMAND} --build ${WORK_DIR}/pkg -j1)
step("run (find_package)" ${WORK_DIR}/pkg/user_main)
