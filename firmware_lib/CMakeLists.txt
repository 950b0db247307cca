# firmware_lib — Keel's controller runtime (no heap, no exceptions, no RTTI).
add_library(keel_firmware INTERFACE)
add_library(keel::firmware ALIAS keel_firmware)
target_include_directories(keel_firmware INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(keel_firmware INTERFACE Eigen3::Eigen)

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
