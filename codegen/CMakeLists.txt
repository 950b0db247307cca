# keel-codegen (host only): URDF (urdfdom) + robot spec -> generated/<robot>/.
find_package(urdfdom REQUIRED)
find_path(KEEL_TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)

add_executable(keel-codegen
  src/main.cpp
  src/urdf_reader.cpp
  src/spec.cpp
  src/model_builder.cpp
  src/emit_util.cpp
  src/emit_model.cpp
  src/emit_kinematics.cpp
  src/emit_crba.cpp
  src/emit_rnea.cpp
  src/emit_centroidal.cpp
  src/emit_local.cpp
  src/emit_dynamics.cpp
  src/output.cpp)
target_include_directories(keel-codegen SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${KEEL_TINYXML_INCLUDE_DIR})
target_link_libraries(keel-codegen PRIVATE urdfdom::urdfdom_model Eigen3::Eigen keel_warnings)
add_executable(keel::codegen ALIAS keel-codegen)

