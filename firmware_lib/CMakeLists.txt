# firmware_lib — Keel's controller runtime (no heap, no exceptions, no RTTI).
add_library(keel_firmware INTERFACE)
add_library(keel::firmware ALIAS keel_firmware)
target_include_directories(keel_firmware INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(keel_firmware INTERFACE Eigen3::Eigen)

# keel_qp: the QP solver's explicit instantiations (templates in include/keel/qp/), compiled with
# the firmware flags; -fstack-usage writes solver_instances.cpp.su into the build tree.
add_library(keel_qp STATIC src/qp/solver_instances.cpp)
add_library(keel::qp ALIAS keel_qp)
target_link_libraries(keel_qp PUBLIC keel_firmware PRIVATE keel_firmware_flags)
target_link_libraries(keel_qp INTERFACE keel_deterministic)
target_compile_options(keel_qp PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fstack-usage>)
