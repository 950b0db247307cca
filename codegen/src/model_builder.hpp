// Model building: URDF tree -> rigid bodies (fixed joints merged into their parent body, each
// merged link kept as a named frame), the spec applied (base, joint order, armature, frames).
#pragma once

#include <string>
#include <vector>

#include "robot_description.hpp"
#include "spec.hpp"

namespace keel::codegen {

/// One rigid body of the dynamics tree: a moving URDF link plus every link welded to it.
struct Body {
  std::string link;        ///< the URDF link that starts this body (its frame is the body frame)
  int parent = -1;         ///< parent body (-1: the root / base)
  int joint = -1;          ///< index into Model::joints (-1: the root)
  Pose X_PJ;               ///< parent body frame -> this body's frame at q = 0 (the joint frame)
  MassProperties mp;       ///< merged mass properties, body frame, about the merged CoM
  std::vector<int> children;
  double subtree_mass = 0; ///< mass of this body and all its descendants [kg]
};

struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  int body = -1;             ///< the body this joint moves
  Vec3 axis = Vec3::UnitX(); ///< unit axis in the joint (= body) frame
  int axis_index = -1;       ///< 0/1/2 when axis = ±e_k exactly, else -1
  double axis_sign = 1.0;
  int v = -1, q = -1;        ///< indices in v and q
  bool has_limits = false;
  double lower = 0, upper = 0, velocity = 0, effort = 0;
  double armature = 0;
};

/// A URDF link as a frame rigidly attached to a body.
struct LinkFrame {
  std::string name;
  int body = -1;
  Pose X_BL;  ///< body frame -> link frame
};

struct OpFrame {
  std::string name, link;
  int body = -1;
  Pose X_BF;  ///< body frame -> operational frame
  Vec3 xyz = Vec3::Zero(), rpy = Vec3::Zero();  ///< as given, relative to `link`
};

struct Model {
  std::string name;        ///< namespace keel::<name>
  std::string urdf_file, spec_file;
  std::string urdf_robot_name;
  bool floating = true;
  std::vector<Body> bodies;       ///< depth-first preorder from the root, children in URDF file order
  std::vector<Joint> joints;      ///< in v order (the spec's joint order)
  std::vector<LinkFrame> links;   ///< every URDF link, file order
  std::vector<OpFrame> frames;    ///< operational frames
  int nq = 0, nv = 0, nj = 0;
  double total_mass = 0;
  /// v index of the joint moving body b (-1 for the root).
  int vOf(int b) const { return bodies[b].joint < 0 ? -1 : joints[bodies[b].joint].v; }
  /// True when body a is b or an ancestor of b.
  bool isAncestorOrSelf(int a, int b) const;
};

/// Throws Refusal (see urdf_reader.hpp for the list). `spec` may be null.
Model buildModel(const UrdfRobot& urdf, const Spec* spec);

}  // namespace keel::codegen
