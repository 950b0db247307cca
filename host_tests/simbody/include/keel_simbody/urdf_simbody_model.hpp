// An independent URDF -> Simbody model builder, the reference of the parity tests and the plant.
// It shares no code with codegen/: it reads the URDF through urdfdom and builds Simbody
// mobilized bodies directly.
//
// Modelling choices (documented once, here):
//   * Floating base: MobilizedBody::Free between Ground and the root link (identity F and M
//     frames, so X_FM = X_WB). Fixed base: MobilizedBody::Weld to Ground.
//   * revolute / continuous: MobilizedBody::Pin. Pin turns about the z axis of its F/M frames, so
//     F = X_PJ · R_align and M = R_align with R_align taking z to the URDF axis (any unit axis,
//     negative ones included): X_PC(q) = X_PJ · Rot(axis, q), exactly the URDF joint.
//   * prismatic: MobilizedBody::Slider (translates along x), R_align takes x to the axis.
//   * fixed: MobilizedBody::Weld — every URDF link is its own Simbody body, the link frame is
//     the body frame. The generator merges fixed links instead, so the parity test checks
//     the merge (parallel-axis shift, rotation of inertias) against Simbody's own composite.
//   * Mass properties: URDF gives I about the CoM in the <inertial> frame (rpy R_LI, CoM c).
//     Simbody wants the inertia about the body origin in the body frame:
//     I_Lo = R_LI I_c R_LIᵀ + m (|c|² 1 − c cᵀ) (parallel-axis theorem, Featherstone RBDA §2.13).
//   * Links without <inertial> are massless (m = 0); they are only legal behind fixed joints
//     (the generator refuses massless moving bodies) and a massless Weld body is fine in Simbody.
//   * Armature is NOT part of this multibody model: the reference adds diag(armature) to M
//     explicitly (see simbody_reference.hpp), and the plant models it with rotor bodies
//     (host_tests/sim/).
//   * urdfdom keeps children in a std::map (alphabetical by name); nothing here depends on that
//     order: joints are addressed by name and the Keel joint order is given explicitly.
#pragma once

#include <Simbody.h>

#include <map>
#include <string>
#include <vector>

namespace keel::simbody {

/// Options of the URDF -> Simbody build.
struct ModelOptions {
  /// Actuated joint names in the Keel (generated model) order. Empty: depth-first order of the
  /// tree as urdfdom builds it. Every moving URDF joint must be named exactly once.
  std::vector<std::string> joint_order;
  /// true: Free mobilizer at the root (Keel floating base); false: root welded to Ground.
  bool floating_base = true;
  /// Link mass scale factors (mass and inertia scaled together, CoM unchanged), e.g.
  /// {"torso_link", 1.1} for a 10% heavier torso. Unknown names are an error.
  std::map<std::string, double> mass_scale;
  /// Add a Force::Gravity element (9.81 m/s² along −z). The reference functions never rely
  /// on it (they apply gravity explicitly); the plant does.
  bool add_gravity_force = false;
};

/// One URDF link as a Simbody body.
struct LinkBody {
  std::string name;
  SimTK::MobilizedBodyIndex mobod;  ///< the Simbody body carrying this link (its frame = link frame)
  double mass = 0.0;                ///< kg
  SimTK::Vec3 com_L;                ///< CoM in the link frame [m]
};

/// One moving (actuated) joint, in Keel order.
struct JointDof {
  std::string name;
  SimTK::MobilizedBodyIndex mobod;  ///< Pin or Slider whose single q/u is this joint
  double lower = 0, upper = 0;      ///< position limits [rad or m] (±inf for continuous)
  double velocity = 0, effort = 0;  ///< limits [rad/s or m/s], [N·m or N]
};

/// The built Simbody system. Build: construct, optionally add forces/contact to system(),
/// then call finalize() once (realizeTopology + realizeModel).
class UrdfSimbodyModel {
 public:
  UrdfSimbodyModel(const std::string& urdf_path, const ModelOptions& options);
  UrdfSimbodyModel(const UrdfSimbodyModel&) = delete;
  UrdfSimbodyModel& operator=(const UrdfSimbodyModel&) = delete;

  /// realizeTopology + realizeModel; the default state is then available.
  void finalize();

  SimTK::MultibodySystem& system() { return system_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  SimTK::SimbodyMatterSubsystem& matter() { return matter_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  SimTK::GeneralForceSubsystem& forces() { return forces_; }
  /// The default state after finalize() (q = 0 joints, identity base, zero velocity).
  const SimTK::State& defaultState() const { return default_state_; }

  bool floatingBase() const { return floating_; }
  int nj() const { return static_cast<int>(joints_.size()); }
  int nq() const { return (floating_ ? 7 : 0) + nj(); }  ///< Keel sizes
  int nv() const { return (floating_ ? 6 : 0) + nj(); }
  double totalMass() const { return total_mass_; }

  /// Root link body (Free or Weld mobilizer to Ground).
  const SimTK::MobilizedBody& base() const { return matter_.getMobilizedBody(base_); }
  const std::vector<JointDof>& joints() const { return joints_; }
  const std::vector<LinkBody>& links() const { return links_; }
  /// Link by URDF name; aborts with a message for an unknown name.
  const LinkBody& link(const std::string& name) const;
  bool hasLink(const std::string& name) const { return link_index_.count(name) != 0; }

  /// Simbody u index of Keel velocity coordinate k (0..nv-1). For the floating base Keel
  /// k = 0..5 is [v_B; ω_B], Simbody's Free u is [ω_W; v_W]: see keel_state_map.hpp for the
  /// (non-permutation) map; this returns the joint indices only (k ≥ 6 for a floating base).
  int simbodyUIndexOfJoint(int j) const { return joint_u_index_[j]; }
  int simbodyQIndexOfJoint(int j) const { return joint_q_index_[j]; }
  int baseUIndex() const { return base_u_index_; }  ///< first of the 6 Free u's
  int baseQIndex() const { return base_q_index_; }  ///< first of the 7 Free q's (w,x,y,z, p)

 private:
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::State default_state_;
  bool floating_ = true;
  bool finalized_ = false;
  double total_mass_ = 0.0;
  SimTK::MobilizedBodyIndex base_;
  std::vector<JointDof> joints_;
  std::vector<LinkBody> links_;
  std::map<std::string, int> link_index_;
  std::vector<int> joint_u_index_, joint_q_index_;
  int base_u_index_ = -1, base_q_index_ = -1;
};

}  // namespace keel::simbody
