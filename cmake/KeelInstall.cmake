# Install and export rules: keel-codegen, the firmware_lib headers, the flag targets, the CMake
# modules and keelConfig.cmake, so that a user project can find_package(keel) and call
# keel_add_robot().
include_guard(GLOBAL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set_target_properties(keel_firmware PROPERTIES EXPORT_NAME firmware)
set_target_properties(keel_deterministic PROPERTIES EXPORT_NAME deterministic)
set_target_properties(keel_warnings PROPERTIES EXPORT_NAME warnings)
set_target_properties(keel_firmware_flags PROPERTIES EXPORT_NAME firmware_flags)
install(TARGETS keel_firmware keel_deterministic keel_warnings keel_firmware_flags EXPORT keelTargets)
if(TARGET keel-codegen)
  set_target_properties(keel-codegen PROPERTIES EXPORT_NAME codegen)
  install(TARGETS keel-codegen EXPORT keelTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware_lib/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(KEEL_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/keel)
install(EXPORT keelTargets NAMESPACE keel:: DESTINATION ${KEEL_CMAKE_INSTALL_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/keelConfig.cmake.in
  ${PROJECT_BINARY_DIR}/keelConfig.cmake INSTALL_DESTINATION ${KEEL_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/keelConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/keelConfig.cmake ${PROJECT_BINARY_DIR}/keelConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/KeelRobot.cmake DESTINATION ${KEEL_CMAKE_INSTALL_DIR})
