// Reference rigid-body quantities in Keel's convention, computed by Simbody.
//
// Every quantity is produced by a Simbody operator and converted by the explicit maps of
// keel_state_map.hpp (T, Ṫv, P6). Velocity-product terms come from Simbody's own bias
// computations (calcResidualForceIgnoringConstraints with u̇ = Ṫv, calcBiasForFrameJacobian),
// never from finite differences.
//
//   M    = Tᵀ calcM T + diag(0_base, armature)        (armature added explicitly: Simbody's
//                                                       multibody model has no rotor inertia)
//   h    = Tᵀ r(u̇ = Ṫv)   where r(u̇) = calcResidualForceIgnoringConstraints(s, 0, F_grav, u̇)
//                           = M_S u̇ + C_S u − F_grav (gravity applied explicitly at each CoM)
//   g    = Tᵀ r(u̇ = 0) at u = 0
//   J_F  = P6 calcFrameJacobian(F) T,  J̇_F v = P6 (calcBiasForFrameJacobian(F) + J_S,F Ṫv)
//   CoM  = calcSystemMassCenterLocationInGround; J_com and J̇_com v are the mass-weighted sums
//          of the linear rows of the frame Jacobians/biases at every body's mass centre.
//   A    (Orin & Goswami 2008, eq. 20 as a sum over bodies, [linear; angular about the CoM] in W):
//          A_S = Σ_i [ m_i J_ci,v ; I_ci,W J_ci,ω + m_i [p_ci − c]× J_ci,v ]   (J_ci: frame
//          Jacobian of body i at its CoM), A = A_S T.
//   Ȧv   = Σ_i [ m_i b_ci,v ; (p_ci − c) × m_i b_ci,v + I_ci,W b_ci,ω + ω_i × I_ci,W ω_i ] + A_S Ṫv
//          with b_ci = calcBiasForFrameJacobian at c_i. (d/dt of Σ (p_ci − c) × m_i v_ci has
//          no velocity-product term: Σ (v_ci − ċ) × m_i v_ci = −ċ × m ċ = 0.)
//   hg_simbody = calcSystemCentralMomentum reordered to [linear; angular]; compare with A v.
#pragma once

#include <string>
#include <vector>

#include "keel_simbody/keel_state_map.hpp"

namespace keel::simbody {

using Vec6 = Eigen::Matrix<double, 6, 1>;

/// An operational frame: a fixed placement X_LF (R_LF, p_LF_L) on a URDF link L.
struct FrameDef {
  std::string name;
  std::string link;
  Eigen::Matrix3d R_LF = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_LF_L = Eigen::Vector3d::Zero();  ///< [m]
};

/// All reference outputs at one state (q, v), Keel convention.
struct Reference {
  MatX M;                              ///< nv × nv, armature on the joint diagonal
  VecX h, g;                           ///< nv: C(q,v) v + g(q), and g(q)   [N, N·m]
  std::vector<Eigen::Matrix3d> R_WL;   ///< per model link (UrdfSimbodyModel::links() order)
  std::vector<Eigen::Vector3d> p_WL;   ///< [m]
  std::vector<Eigen::Matrix3d> R_WF;   ///< per FrameDef
  std::vector<Eigen::Vector3d> p_WF;   ///< [m]
  std::vector<MatX> J;                 ///< per FrameDef, 6 × nv, LOCAL_WORLD_ALIGNED [lin; ang]
  std::vector<Vec6> Jdot_v;            ///< per FrameDef, classical [p̈; ω̇] bias [m/s², rad/s²]
  Eigen::Vector3d com;                 ///< p_WCom_W [m]
  MatX Jcom;                           ///< 3 × nv
  Eigen::Vector3d Jcom_dot_v;          ///< [m/s²]
  MatX Ag;                             ///< 6 × nv centroidal momentum matrix [lin; ang about CoM]
  Vec6 Ag_dot_v;                       ///< [N, N·m]
  Vec6 hg_simbody;                     ///< Simbody's central momentum as [linear; angular]
};

/// Gravity (9.81 m/s² along −z at every link's CoM) as Simbody body forces: one spatial force
/// [torque about the body origin; force], in Ground, per mobilized body (Ground included).
SimTK::Vector_<SimTK::SpatialVec> gravityBodyForces(const UrdfSimbodyModel& model, const SimTK::State& s);

/// Computes Reference quantities for one model and a set of operational frames.
class SimbodyReference {
 public:
  /// @param model     finalized model (not owned; must outlive this object)
  /// @param frames    operational frames (link names must exist in the model)
  /// @param armature  NJ reflected rotor inertias [kg·m²] (Keel joint order), or empty = zero
  SimbodyReference(const UrdfSimbodyModel& model, std::vector<FrameDef> frames, VecX armature);

  /// Fills every field of *out at (q [nq], v [nv]).
  void compute(const VecX& q, const VecX& v, Reference* out);
  /// τ = M a + h (armature included) by Simbody's inverse dynamics at (q, v, a) [nv each].
  VecX rnea(const VecX& q, const VecX& v, const VecX& a);

  /// The internal state, realized to Velocity at the last (q, v).
  const SimTK::State& state() const { return state_; }
  const std::vector<FrameDef>& frames() const { return frames_; }
  const UrdfSimbodyModel& model() const { return model_; }

  /// Gravity as Simbody body forces (one per mobilized body incl. Ground), at the CoMs.
  SimTK::Vector_<SimTK::SpatialVec> gravityBodyForces(const SimTK::State& s) const;

 private:
  const UrdfSimbodyModel& model_;
  std::vector<FrameDef> frames_;
  VecX armature_;
  SimTK::State state_;
  SimTK::Array_<SimTK::MobilizedBodyIndex> frame_bodies_, com_bodies_;
  SimTK::Array_<SimTK::Vec3> frame_stations_, com_stations_;
};

}  // namespace keel::simbody
