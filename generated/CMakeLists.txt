# Committed generated dynamics (one folder per robot). Only keel-codegen writes these files;
# host_tests/codegen checks they are not stale.
foreach(robot g1 tron1)
  add_library(keel_${robot} STATIC ${robot}/${robot}_dynamics.cpp)
  add_library(keel::${robot} ALIAS keel_${robot})
  target_include_directories(keel_${robot} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${robot}> $<INSTALL_INTERFACE:include/keel/generated/${robot}>)
  # keel_deterministic is PUBLIC: EIGEN_DONT_VECTORIZE changes Eigen's ABI, so every user of the
  # headers must see it too.
  target_link_libraries(keel_${robot} PUBLIC keel::firmware keel::deterministic PRIVATE keel::firmware_flags)
  keel_apply_dynamics_arch_flags(keel_${robot})  # KEEL_ARCH_FLAGS (cmake/KeelRobot.cmake)
endforeach()
