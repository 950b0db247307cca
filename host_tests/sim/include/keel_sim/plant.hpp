// The simulated plant: a URDF robot on flat ground in Simbody, with compliant Hunt–Crossley
// contact at the URDF's collision spheres of chosen links, armature modelled exactly as in the
// controller's mass matrix, and a zero-order hold of the joint torques.
//
// Physics (../shared/NOTES.md, "Simbody as a closed-loop simulator"):
//   * ground: ContactGeometry::HalfSpace on Ground, rotated so that the solid is z < 0;
//   * feet:   ContactGeometry::Sphere at every URDF <collision><sphere> of `contact_links`
//             (G1: the 4 sole spheres r = 5 mm of each ankle_roll_link; TRON1: the r = 32 mm
//             sphere at foot_*_Link), one contact clique per robot so spheres never collide;
//   * CompliantContactSubsystem (Hunt–Crossley normal force with plane-strain modulus E and
//     dissipation c, Stribeck-free friction μs/μd/μv with a transition velocity).
//   * Armature a_j (reflected rotor inertia, kg·m²): the controller adds D = diag(0, a) to M.
//     The plant integrates exactly (M + D) u̇ = f_applied − C u, two interchangeable ways:
//     - kExactForce (default): a Force::Custom element computes, at Dynamics stage, every other
//       applied force (gravity, the DiscreteForces torques/pushes, the compliant contact forces,
//       which Simbody realizes on demand), forms r = C u − f_applied with
//       calcResidualForceIgnoringConstraints, solves (M + D) u̇* = −r with M from
//       CompositeMassMatrix (below) and an LDLT, and applies f_arm = −D u̇*. Simbody then computes u̇ = M⁻¹(f_applied + f_arm − C u), and
//       M u̇* = f_applied − C u − D u̇* shows u̇ = u̇* exactly. Cost: one CRBA per evaluation.
//     - kRotorConstraint (cross-check, ~12× slower): per joint a rotor body of mass a_j on a
//       Slider to Ground (along Ground x: gravity does no work on it), its speed tied to the
//       joint rate by a Constraint::SpeedCoupler; its kinetic energy ½ a_j q̇_j² is exactly D.
//     Both give (M + D) v̇ + h = Sᵀτ + J_cᵀ f, with no gyroscopic or parent coupling terms
//     (a physical rotor on the parent link would add those; the controller's model has none).
//   * Gravity (9.81 m/s², −z) is applied by the same custom element at every link's CoM.
//   * Zero-order hold: joint torques and pushes live in a Force::DiscreteForces, set once per
//     tick, then integrator.reinitialize(Stage::Dynamics, false) and stepTo() the tick boundary
//     (looped: stepTo can return early); interpolation is disabled.
//   * State I/O in Keel's convention (keel_state_map.hpp).
#pragma once

#include <Simbody.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "keel_simbody/keel_state_map.hpp"
#include "keel_simbody/simbody_reference.hpp"
#include "keel_simbody/urdf_simbody_model.hpp"

namespace keel::sim {

using simbody::VecX;

/// Hunt–Crossley compliant contact parameters (Simbody ContactMaterial).
struct ContactParams {
  double plane_strain_modulus = 1e7;   ///< E/(1−ν²) [Pa]
  double dissipation = 1.0;            ///< Hunt–Crossley c [s/m]
  double mu_static = 1.0;              ///< [-]
  double mu_dynamic = 0.8;             ///< [-]
  double mu_viscous = 0.0;             ///< [1/(m/s)]
  double transition_velocity = 0.01;   ///< stick–slip transition [m/s]
};

enum class IntegratorKind { kRungeKutta3, kSemiExplicitEuler2, kRungeKuttaMerson };
enum class ArmatureModel { kExactForce, kRotorConstraint };

struct PlantOptions {
  std::string urdf;                          ///< robot URDF
  std::vector<std::string> joint_order;      ///< Keel joint order (empty: urdfdom DFS)
  std::vector<double> armature;              ///< NJ reflected rotor inertias [kg·m²] (empty: 0)
  std::vector<std::string> contact_links;    ///< links whose URDF collision spheres touch ground
  ContactParams contact;
  std::map<std::string, double> mass_scale;  ///< e.g. {"torso_link", 1.1}
  ArmatureModel armature_model = ArmatureModel::kExactForce;
  /// SemiExplicitEuler2 is the default: on the G1 stance test it is stable and ~1.6× faster
  /// than RK3 (thread-CPU real-time factor 1.9 vs 1.2 at accuracy 1e-3, same forces to 0.01%).
  IntegratorKind integrator = IntegratorKind::kSemiExplicitEuler2;
  double accuracy = 1e-3;                    ///< integrator relative accuracy
};

/// Contact state of one sphere after the last step.
struct SphereContact {
  std::string link;
  Eigen::Vector3d center_L;     ///< sphere centre in the link frame [m]
  double radius = 0;            ///< [m]
  Eigen::Vector3d center_W;     ///< sphere centre in W [m]
  Eigen::Vector3d force_W;      ///< contact force on the robot, in W [N] (0 when not touching)
  Eigen::Vector3d point_W;      ///< contact point in W [m] (valid when in_contact)
  bool in_contact = false;
};

/// The joint-space mass matrix of a Simbody tree by the composite-rigid-body algorithm on
/// Simbody's own kinematics (Featherstone, Rigid Body Dynamics Algorithms, 2008, §6.2, in the
/// common frame G): composite inertias R_b about each body origin Bo
/// (calcCompositeBodyInertias, O(n)) and hinge columns H_k (MobilizedBody::getHCol: the
/// cross-body velocity at Bo, in G). For a mobility k of body b and a mobility j of b or of an
/// ancestor a, M_jk = H_jᵀ F with F = R_b H_k shifted from Bo_b to Bo_a (n ← n + (p_b − p_a) × f).
/// The same matrix as SimbodyMatterSubsystem::calcM (which applies M to the n unit vectors,
/// O(n²), one allocation per column) to rounding, indexed by Simbody's UIndex like calcM;
/// plant_drop_test checks the two against each other. The plant's exact armature force solves
/// with it at every force evaluation. Trees only (no constraints are looked at).
class CompositeMassMatrix {
 public:
  explicit CompositeMassMatrix(const SimTK::SimbodyMatterSubsystem& matter) : matter_(matter) {}
  /// M (nu × nu) at s, which must be realized to Stage::Position.
  void compute(const SimTK::State& s, Eigen::MatrixXd& M);

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  SimTK::Array_<SimTK::SpatialInertia, SimTK::MobilizedBodyIndex> R_;
  std::vector<SimTK::SpatialVec> H_;  // per UIndex
  std::vector<SimTK::Vec3> p_;        // body origins in G, per MobilizedBodyIndex
};

class Plant {
 public:
  explicit Plant(const PlantOptions& options);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  int nq() const { return model_->nq(); }
  int nv() const { return model_->nv(); }
  int nj() const { return model_->nj(); }
  const simbody::UrdfSimbodyModel& model() const { return *model_; }

  /// Sets the state (Keel q [nq], v [nv]), time kept; resets the slip tracker.
  void setState(const VecX& q, const VecX& v);
  /// Current state in Keel convention.
  void state(VecX* q, VecX* v) const;
  /// Advances by dt [s] with joint torques tau [NJ, N·m] held constant (zero-order hold).
  void step(const VecX& tau, double dt);
  /// A force f_W [N] (in W) at the base origin for `duration` [s] from now (held per step).
  void applyBaseForce(const Eigen::Vector3d& f_W, double duration);
  /// A force f_W [N] (in W) at the origin of URDF link `link` for `duration` [s] from now (one
  /// per link: a new call replaces it). Fault injection (faults.hpp): a foot pulled off the ground.
  void applyLinkForce(const std::string& link, const Eigen::Vector3d& f_W, double duration);
  double time() const;

  /// Every contact sphere with its force after the last step.
  const std::vector<SphereContact>& contacts() const { return contacts_; }
  /// Sum of the contact forces on the robot [N], in W.
  Eigen::Vector3d totalContactForce() const;
  /// Largest horizontal displacement [m] of a sphere centre while it stayed in contact, since
  /// the last setState()/resetSlip() (a sphere re-anchors at each touch-down).
  double maxFootSlip() const { return max_slip_; }
  void resetSlip();
  /// Generalised acceleration a = v̇ (Keel convention, nv) at the current state and held inputs.
  VecX acceleration() const;
  /// Integrator steps taken so far (cost diagnostics).
  long integratorSteps() const;

 private:
  void updateContacts();

  std::unique_ptr<simbody::UrdfSimbodyModel> model_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<SphereContact> contacts_;
  std::vector<bool> anchored_;
  std::vector<Eigen::Vector2d> anchor_;
  double max_slip_ = 0;
  Eigen::Vector3d push_f_W_ = Eigen::Vector3d::Zero();
  double push_until_ = -1;
  struct LinkForce {
    std::string link;
    Eigen::Vector3d f_W;
    double until;
  };
  std::vector<LinkForce> link_forces_;
};

}  // namespace keel::sim
