# Keel — offline URDF→C++ dynamics generator and embedded whole-body controller.
#
#   codegen/       keel-codegen (host only, urdfdom)
#   generated/     committed generated dynamics for the G1 and the TRON1
#   firmware_lib/  the controller runtime: QP solver, WBC, loop (no heap, no exceptions)
#   host_tests/    GoogleTest + Simbody reference + benchmarks (host only)
cmake_minimum_required(VERSION 3.22)
project(keel VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Where the upstream URDFs live. They are never copied into the project.
set(KEEL_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/models" CACHE PATH
    "Folder holding g1_29dof.urdf and pointfoot_PF_TRON1A.urdf")
set(KEEL_QP_FIXTURES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/qp" CACHE PATH
    "Folder holding the WBC QP fixtures (tests and keel-qp-bench)")
get_filename_component(KEEL_MODELS_DIR "${KEEL_MODELS_DIR}" ABSOLUTE)
get_filename_component(KEEL_QP_FIXTURES_DIR "${KEEL_QP_FIXTURES_DIR}" ABSOLUTE)

option(KEEL_BUILD_CODEGEN "Build keel-codegen (needs urdfdom; host only)" ON)
option(KEEL_BUILD_TESTS "Build host tests and benchmarks (needs Simbody, GoogleTest, Google Benchmark)" ON)

include(KeelFlags)

find_package(Eigen3 3.4 CONFIG REQUIRED)

add_subdirectory(firmware_lib)
if(KEEL_BUILD_CODEGEN)
  add_subdirectory(codegen)
endif()
include(KeelRobot)
add_subdirectory(generated)
include(KeelInstall)
if(KEEL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(host_tests)
endif()
