// Keel conventions — the single place they are defined. Every boundary (URDF, Simbody,
// robot driver, logs) converts to these explicitly and is covered by a round-trip test.
//
// Units: SI throughout (m, kg, s, rad, N, N·m). Gravity g = 9.81 m/s² along −z of World.
//
// Frames and names (Drake-style monogram notation):
//   W  world (inertial), z up.     B  floating base body (G1: pelvis, TRON1: base_Link).
//   p_AB_C : position of B's origin relative to A's origin, expressed in frame C.
//   R_AB   : rotation taking vectors expressed in B to vectors expressed in A.
//   X_AB   : rigid transform (R_AB, p_AB_A).
//
// Configuration q (size NQ = 7 + NJ for a floating base, NJ for a fixed base):
//   q = [ p_WB_W (3) ; quat_WB as (x, y, z, w) (4) ; q_j (NJ) ]
//   The quaternion is Hamilton, unit norm, stored x y z w (Eigen's coeffs() order, Pinocchio's
//   order). NOTE: Simbody stores (w, x, y, z), and so do the shared QP fixture states.
//
// Generalised velocity v (size NV = 6 + NJ, or NJ):
//   v = [ v_WB_B (3) : base-origin linear velocity, expressed in B ;
//         w_WB_B (3) : base angular velocity, expressed in B ;
//         qdot_j (NJ) ]
//   i.e. the body-frame ("LOCAL") spatial velocity of the base, [linear; angular].
//   NOTE: the shared QP fixtures use linear velocity in W (MuJoCo's free joint); Simbody's Free
//   mobilizer uses [angular in W; linear in W]. Convert with keel/spatial/floating_base.hpp.
//   The generalised acceleration a = dv/dt in the same coordinates (the base part is the
//   body-frame spatial acceleration, not the derivative of a world-frame velocity).
//
// Joint order: the spec's joint order (models/<robot>/*.spec); without a spec, URDF file
//   order. For the G1 and the TRON1 both equal the vendors' motor index order.
//
// Spatial vectors: [linear; angular] (motion: [v; ω], force: [f; n]).
//
// Frame Jacobians J (6×NV) and drifts J̇·v (6): LOCAL_WORLD_ALIGNED — the velocity of the
//   frame's origin and its angular velocity, both expressed in W:  [ṗ_WF_W; ω_WF_W] = J v.
//   J̇·v is the classical (not spatial) acceleration bias: [p̈_WF_W; ω̇_WF_W] = J a + J̇·v.
//
// Centre of mass: p_WCom_W, J_com (3×NV) with ṗ_com = J_com v, p̈_com = J_com a + J̇_com·v.
// Centroidal momentum (Orin & Goswami 2008): h_G = [linear; angular about the CoM], in W
//   (axes of W, reference point the CoM): h_G = A v,  ḣ_G = A a + Ȧ·v.
//
// Armature (reflected rotor inertia, kg·m²): added to M's joint diagonal, identically in the
//   controller and in the simulated plant.
#pragma once

namespace keel {

/// Gravity magnitude [m/s²], acting along −z of World.
inline constexpr double kGravity = 9.81;

/// Index layout of a floating-base configuration q.
struct FloatingBaseLayout {
  static constexpr int kPos = 0;    ///< p_WB_W, 3
  static constexpr int kQuat = 3;   ///< quaternion x, y, z, w, 4
  static constexpr int kJointQ = 7; ///< first joint angle
  static constexpr int kLinVel = 0; ///< v_WB_B, 3
  static constexpr int kAngVel = 3; ///< w_WB_B, 3
  static constexpr int kJointV = 6; ///< first joint rate
};

}  // namespace keel
