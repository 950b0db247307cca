# firmware_lib — Keel's controller runtime (no heap, no exceptions, no RTTI).
add_library(keel_firmware INTERFACE)
add_library(keel::firmware ALIAS keel_firmware)
target_include_directories(keel_firmware INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(keel_firmware INTERFACE Eigen3::Eigen)
