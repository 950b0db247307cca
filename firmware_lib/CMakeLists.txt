# firmware_lib — Keel's controller runtime (no heap, no exceptions, no RTTI).
add_library(keel_firmware INTERFACE)
add_library(keel::firmware ALIAS keel_firmware)
target_include_directories(keel_firmware INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# keel_deterministic is part of the interface: EIGEN_DONT_VECTORIZE changes the layout of
# fixed-size Eigen members, so every translation unit that shares Keel's types must see it.
target_link_libraries(keel_firmware INTERFACE Eigen3::Eigen keel_deterministic)

# keel_loop: the real-time loop runtime (headers in include/keel/loop/; rt_setup is Linux-only
# code with a non-Linux stub).
# instantiate.cpp compiles every loop template once under the firmware flags.
add_library(keel_loop STATIC src/loop/rt_setup.cpp src/loop/instantiate.cpp)
add_library(keel::loop ALIAS keel_loop)
target_link_libraries(keel_loop PUBLIC keel_firmware PRIVATE keel::firmware_flags)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  find_package(Threads REQUIRED)
  target_link_libraries(keel_loop PUBLIC Threads::Threads)
endif()

# keel_qp: the QP solver's explicit instantiations (templates in include/keel/qp/), compiled with
# the firmware flags and KEEL_ARCH_FLAGS (AVX2 on native x86-64 builds, cmake/KeelRobot.cmake);
# -fstack-usage writes solver_instances.cpp.su into the build tree.
add_library(keel_qp STATIC src/qp/solver_instances.cpp)
add_library(keel::qp ALIAS keel_qp)
target_link_libraries(keel_qp PUBLIC keel_firmware PRIVATE keel_firmware_flags)
target_link_libraries(keel_qp INTERFACE keel_deterministic)
target_compile_options(keel_qp PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fstack-usage>)
keel_apply_arch_flags(keel_qp)
