# A user's own project that adds a robot with keel_add_robot(), either through
# add_subdirectory() of a Keel checkout (KEEL_VIA=subdirectory) or an installed Keel
# (KEEL_VIA=package, find_package(keel)). Driven by run.cmake (CTest keel_add_robot_external_project).
cmake_minimum_required(VERSION 3.22)
project(keel_user_robot CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(KEEL_VIA STREQUAL "subdirectory")
  set(KEEL_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  add_subdirectory(${KEEL_SOURCE_DIR} keel EXCLUDE_FROM_ALL)
else()
  find_package(keel REQUIRED)
endif()

keel_add_robot(NAME little_arm URDF ${TEST_URDF})
add_executable(user_main main.cpp)
target_link_libraries(user_main PRIVATE keel::little_arm)
