// The robot spec (models/<robot>/<robot>.spec): a small line-based text format, documented in
// models/README.md. Parsing only; applying it to a URDF is buildModel()'s job.
#pragma once

#include <string>
#include <vector>

#include "robot_description.hpp"

namespace keel::codegen {

struct SpecJoint {
  std::string name;
  double armature = 0.0;  ///< reflected rotor inertia [kg m^2] (or [kg] for a prismatic joint)
  int line = 0;
};

struct SpecFrame {
  std::string name, link;
  Vec3 xyz = Vec3::Zero();  ///< p_LF_L [m]
  Vec3 rpy = Vec3::Zero();  ///< URDF rpy of the frame in the link [rad]
  int line = 0;
};

struct Spec {
  std::string file;
  std::string robot;        ///< C++ namespace name (keel::<robot>)
  bool has_base = false;
  bool floating = true;
  std::string base_link;
  int base_line = 0;
  std::vector<SpecJoint> joints;  ///< joint order (empty: URDF file order, zero armature)
  std::vector<SpecFrame> frames;  ///< operational frames (empty: one per link)
};

/// Throws Refusal (file:line: reason) on a syntax error.
Spec readSpec(const std::string& path);

}  // namespace keel::codegen
