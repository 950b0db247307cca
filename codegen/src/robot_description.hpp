// The robot description the generator works on: first as read from the URDF (file order),
// then as a tree of rigid bodies with fixed joints merged (model_builder.hpp).
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace keel::codegen {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// A refusal: the input is not something the generator supports. The message names the file,
/// the element and the reason; main() prints it and exits non-zero without writing anything.
class Refusal : public std::runtime_error {
 public:
  explicit Refusal(const std::string& what) : std::runtime_error(what) {}
};

/// Rigid transform X_AB: R_AB (B's axes in A) and p_AB_A.
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
};
/// X_AC = X_AB * X_BC.
inline Pose compose(const Pose& X_AB, const Pose& X_BC) {
  Pose X_AC;
  X_AC.R = X_AB.R * X_BC.R;
  X_AC.p = X_AB.p + X_AB.R * X_BC.p;
  return X_AC;
}
/// URDF rpy (fixed axes x, then y, then z): R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rotationFromRpy(double roll, double pitch, double yaw);

enum class JointType { Fixed, Revolute, Continuous, Prismatic };

/// Mass properties of one URDF link: about its centre of mass, in link axes (the <inertial>
/// rpy already applied).
struct MassProperties {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();   ///< p_LCom_L [m]
  Mat3 I_c = Mat3::Zero();   ///< inertia about the CoM, link axes [kg m^2]
};

struct UrdfLink {
  std::string name;
  bool has_inertial = false;
  MassProperties inertial;
};

struct UrdfJoint {
  std::string name;
  JointType type = JointType::Fixed;
  std::string parent, child;  ///< link names
  Pose origin;                ///< X_PJ: parent link frame -> joint frame (= child link frame at q = 0)
  Vec3 axis = Vec3::UnitX();  ///< unit axis in the joint frame (moving joints)
  bool has_limits = false;
  double lower = 0, upper = 0, velocity = 0, effort = 0;
};

/// A URDF as read: links and joints in file order, validated as a tree.
struct UrdfRobot {
  std::string file;  ///< path as given (for messages)
  std::string name;  ///< <robot name>
  std::string root;  ///< the root link
  std::vector<UrdfLink> links;    ///< file order
  std::vector<UrdfJoint> joints;  ///< file order
  int linkIndex(const std::string& n) const;
  int jointIndex(const std::string& n) const;
};

}  // namespace keel::codegen
