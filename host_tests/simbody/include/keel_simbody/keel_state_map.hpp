// Explicit conversions between Keel's state convention (firmware_lib/include/keel/conventions.hpp)
// and a Simbody state of a UrdfSimbodyModel.
//
//   Keel    q = [p_WB_W (3); quat_WB x,y,z,w (4); q_j (NJ)]
//           v = [v_WB_B (3); ω_WB_B (3); q̇_j (NJ)]          (base velocity in the BASE frame)
//   Simbody q = [quat_WB w,x,y,z (4); p_WB_W (3)] (Free), then one q per Pin/Slider in Simbody order
//           u = [ω_WB_W (3); v_WB_W (3)] (Free: Ground frame), then one u per Pin/Slider
//
// With R = R_WB the generalised velocities map by u = T v, T = blockdiag([[0, R], [R, 0]], P_j)
// (P_j the joint permutation), an orthogonal map. Differentiating, since Ṙ = R [ω_B]×:
//   u̇ = T a + Ṫ v,  Ṫ v = [ R (ω_B × ω_B) = 0 ; R (ω_B × v_B) ; 0 ]   (Simbody order, angular first)
// Every quantity therefore converts as (Featherstone RBDA §2.? change of coordinates):
//   M = Tᵀ M_S T,  h = Tᵀ (h_S + M_S Ṫv),  g = Tᵀ g_S,
//   J = P6 J_S T,  J̇v = P6 (J̇v_S + J_S Ṫv)          (P6 swaps [ω; v] into [v; ω])
//   Jcom = Jcom_S T,  J̇com v = J̇com v_S + Jcom_S Ṫv,   A = A_S T,  Ȧv = Ȧv_S + A_S Ṫv.
// Forgetting the Ṫv terms is "the classic bug" (../shared/NOTES.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "keel_simbody/urdf_simbody_model.hpp"

namespace keel::simbody {

using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1>;
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;

/// Writes Keel (q [nq], v [nv]) into s and realizes it to Stage::Velocity.
/// The quaternion (unit, else std::runtime_error) is copied into Simbody's (w,x,y,z) slots.
void setKeelState(const UrdfSimbodyModel& model, SimTK::State& s, const VecX& q, const VecX& v);

/// Reads Keel (q [nq], v [nv]) from s (Stage::Position for q, ::Velocity for v).
void getKeelState(const UrdfSimbodyModel& model, const SimTK::State& s, VecX* q, VecX* v);

/// T (nu × nv): Simbody u = T · Keel v at the configuration of s (Stage::Position).
MatX keelToSimbodyVelocityMap(const UrdfSimbodyModel& model, const SimTK::State& s);

/// Ṫv (nu): Simbody u̇ = T a + Ṫv for the Keel velocity v of s (Stage::Velocity).
VecX keelToSimbodyVelocityBias(const UrdfSimbodyModel& model, const SimTK::State& s);

/// Simbody u̇ (nu) from a Keel acceleration a (nv) at the state s (Stage::Velocity).
VecX keelToSimbodyAcceleration(const UrdfSimbodyModel& model, const SimTK::State& s, const VecX& a);

/// Keel a (nv) from Simbody's u̇ (nu) at the state s: a = Tᵀ (u̇ − Ṫv).
VecX simbodyToKeelAcceleration(const UrdfSimbodyModel& model, const SimTK::State& s,
                               const SimTK::Vector& udot);

/// Rotation R_WB of the base from Simbody (body transform in Ground).
Eigen::Matrix3d baseRotation(const UrdfSimbodyModel& model, const SimTK::State& s);

// Small Simbody <-> Eigen helpers.
inline Eigen::Vector3d toEigen(const SimTK::Vec3& x) { return {x[0], x[1], x[2]}; }
inline SimTK::Vec3 toSimTK(const Eigen::Vector3d& x) { return {x[0], x[1], x[2]}; }
Eigen::Matrix3d toEigen(const SimTK::Mat33& R);  // also takes a SimTK::Rotation
VecX toEigen(const SimTK::Vector& x);
MatX toEigen(const SimTK::Matrix& x);
SimTK::Vector toSimTK(const VecX& x);

}  // namespace keel::simbody
