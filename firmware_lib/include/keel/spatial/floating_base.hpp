// Floating-base configuration helpers in the conventions of keel/conventions.hpp:
//   q = [p_WB_W (3); quat_WB x y z w (4); q_j],   v = [v_WB_B (3); w_WB_B (3); qdot_j].
// integrate(q, v, dt) follows the body-frame twist v for dt seconds: X_WB(t) = X_WB exp(t [v]),
// the exponential map on SE(3) (e.g. Sola, Deray, Atchuthan, "A micro Lie theory for state
// estimation in robotics", 2018, eq. 172-174; Murray, Li, Sastry 1994, eq. 2.36). difference() is
// its inverse (the SE(3) log). Fixed size, no heap, header only.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "keel/math/atan2.hpp"
#include "keel/math/sincos.hpp"

namespace keel::spatial {

template <typename S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Matrix3 = Eigen::Matrix<S, 3, 3>;

/// [a]x.
template <typename S>
inline Matrix3<S> hat(const Vector3<S>& a) {
  Matrix3<S> m;
  m << S(0), -a.z(), a.y(), a.z(), S(0), -a.x(), -a.y(), a.x(), S(0);
  return m;
}

/// The SE(3) left Jacobian V(phi) = 1 + (1 - cos t)/t^2 [phi] + (t - sin t)/t^3 [phi]^2, t = |phi|
/// (Taylor series below t = 1e-4, accurate to double precision).
template <typename S>
inline Matrix3<S> se3LeftJacobian(const Vector3<S>& phi) {
  const S t2 = phi.squaredNorm();
  const S t = std::sqrt(t2);
  S a, b;  // (1 - cos t)/t^2, (t - sin t)/t^3
  if (t < S(1e-4)) {
    a = S(0.5) - t2 / S(24);
    b = S(1) / S(6) - t2 / S(120);
  } else {
    a = (S(1) - keel::math::cos(t)) / t2;
    b = (t - keel::math::sin(t)) / (t2 * t);
  }
  const Matrix3<S> K = hat(phi);
  return Matrix3<S>::Identity() + a * K + b * K * K;
}

/// V(phi)^-1 = 1 - [phi]/2 + (1/t^2 - (1 + cos t)/(2 t sin t)) [phi]^2.
template <typename S>
inline Matrix3<S> se3LeftJacobianInverse(const Vector3<S>& phi) {
  const S t2 = phi.squaredNorm();
  const S t = std::sqrt(t2);
  S c;
  if (t < S(1e-4)) {
    c = S(1) / S(12) + t2 / S(720);
  } else {
    c = S(1) / t2 - (S(1) + keel::math::cos(t)) / (S(2) * t * keel::math::sin(t));
  }
  const Matrix3<S> K = hat(phi);
  return Matrix3<S>::Identity() - S(0.5) * K + c * K * K;
}

/// Unit quaternion exp(phi): rotation by |phi| about phi / |phi|.
template <typename S>
inline Eigen::Quaternion<S> quaternionExp(const Vector3<S>& phi) {
  const S t = phi.norm();
  const S half = S(0.5) * t;
  // sin(t/2)/t with its Taylor series near 0.
  const S k = t < S(1e-4) ? S(0.5) - t * t / S(48) : keel::math::sin(half) / t;
  return Eigen::Quaternion<S>(keel::math::cos(half), k * phi.x(), k * phi.y(), k * phi.z());
}

/// log of a unit quaternion: phi with exp(phi) = q, |phi| <= pi (the shortest rotation).
template <typename S>
inline Vector3<S> quaternionLog(Eigen::Quaternion<S> q) {
  if (q.w() < S(0)) q.coeffs() = -q.coeffs();
  const Vector3<S> u = q.vec();
  const S s = u.norm();
  const S t = S(2) * keel::math::atan2(s, q.w());  // rotation angle in [0, pi]
  const S k = s < S(1e-8) ? S(2) / q.w() : t / s;
  return k * u;
}

/// |quat| of the configuration's quaternion minus 1 (0 for a valid configuration).
template <typename Derived>
inline typename Derived::Scalar quaternionNormError(const Eigen::MatrixBase<Derived>& q) {
  using S = typename Derived::Scalar;
  return q.template segment<4>(3).norm() - S(1);
}

/// True when the configuration's quaternion has unit norm within tol.
template <typename Derived>
inline bool isNormalized(const Eigen::MatrixBase<Derived>& q, typename Derived::Scalar tol) {
  using std::abs;
  return abs(quaternionNormError(q)) <= tol;
}

/// Normalises the configuration's quaternion in place (q[3..6]). A zero quaternion becomes identity.
template <typename Derived>
inline void normalizeQuaternion(Eigen::MatrixBase<Derived>& q) {
  using S = typename Derived::Scalar;
  const S n = q.template segment<4>(3).norm();
  if (n > S(0)) {
    q.template segment<4>(3) /= n;
  } else {
    q.template segment<4>(3) << S(0), S(0), S(0), S(1);
  }
}

/// q (+) v dt: the base follows the constant body-frame twist [v_B; w_B] for dt seconds
/// (X_WB' = X_WB exp(dt [v; w])), joints q_j += qdot_j dt. Sizes: q is 7 + n, v is 6 + n.
template <typename S, int NQ, int NV>
inline Eigen::Matrix<S, NQ, 1> integrate(const Eigen::Matrix<S, NQ, 1>& q, const Eigen::Matrix<S, NV, 1>& v, S dt) {
  static_assert(NQ == NV + 1, "floating-base layout: nq = nv + 1");
  Eigen::Matrix<S, NQ, 1> out;
  const Eigen::Quaternion<S> quat(q[6], q[3], q[4], q[5]);
  const Vector3<S> rho = v.template head<3>() * dt;
  const Vector3<S> phi = v.template segment<3>(3) * dt;
  const Vector3<S> dp = se3LeftJacobian<S>(phi) * rho;
  out.template head<3>() = q.template head<3>() + quat.toRotationMatrix() * dp;
  Eigen::Quaternion<S> q1 = quat * quaternionExp<S>(phi);
  q1.normalize();
  out.template segment<4>(3) = q1.coeffs();  // Eigen's coeffs() order is x y z w
  out.template tail<NQ - 7>() = q.template tail<NQ - 7>() + v.template tail<NV - 6>() * dt;
  return out;
}

/// The v (over unit time) with integrate(q0, v, 1) == q1: SE(3) log of X_0^-1 X_1 for the base,
/// q1_j - q0_j for the joints.
template <typename S, int NQ>
inline Eigen::Matrix<S, NQ - 1, 1> difference(const Eigen::Matrix<S, NQ, 1>& q0, const Eigen::Matrix<S, NQ, 1>& q1) {
  Eigen::Matrix<S, NQ - 1, 1> v;
  const Eigen::Quaternion<S> a(q0[6], q0[3], q0[4], q0[5]);
  const Eigen::Quaternion<S> b(q1[6], q1[3], q1[4], q1[5]);
  const Vector3<S> phi = quaternionLog<S>(a.conjugate() * b);
  const Vector3<S> dp = a.toRotationMatrix().transpose() * (q1.template head<3>() - q0.template head<3>());
  v.template head<3>() = se3LeftJacobianInverse<S>(phi) * dp;
  v.template segment<3>(3) = phi;
  v.template tail<NQ - 7>() = q1.template tail<NQ - 7>() - q0.template tail<NQ - 7>();
  return v;
}

// ---- conversions at the boundaries (robot drivers, simulators, logs) ----

/// Quaternion (w, x, y, z) (Simbody, MuJoCo, the shared QP fixtures) -> Keel's (x, y, z, w).
template <typename S>
inline Eigen::Matrix<S, 4, 1> quatWxyzToXyzw(const Eigen::Matrix<S, 4, 1>& wxyz) {
  return Eigen::Matrix<S, 4, 1>(wxyz[1], wxyz[2], wxyz[3], wxyz[0]);
}
/// Keel's (x, y, z, w) -> (w, x, y, z).
template <typename S>
inline Eigen::Matrix<S, 4, 1> quatXyzwToWxyz(const Eigen::Matrix<S, 4, 1>& xyzw) {
  return Eigen::Matrix<S, 4, 1>(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
}

/// World-frame base velocity (v_WB_W: linear velocity of the base origin, w_WB_W: angular
/// velocity, both in W) -> Keel's body-frame [v_WB_B; w_WB_B].
template <typename S>
inline Eigen::Matrix<S, 6, 1> baseVelocityWorldToBody(const Matrix3<S>& R_WB, const Vector3<S>& v_WB_W,
                                                      const Vector3<S>& w_WB_W) {
  Eigen::Matrix<S, 6, 1> vb;
  vb.template head<3>() = R_WB.transpose() * v_WB_W;
  vb.template tail<3>() = R_WB.transpose() * w_WB_W;
  return vb;
}
/// Keel's body-frame [v_WB_B; w_WB_B] -> world-frame (v_WB_W, w_WB_W).
template <typename S>
inline void baseVelocityBodyToWorld(const Matrix3<S>& R_WB, const Eigen::Matrix<S, 6, 1>& vb, Vector3<S>& v_WB_W,
                                    Vector3<S>& w_WB_W) {
  v_WB_W = R_WB * vb.template head<3>();
  w_WB_W = R_WB * vb.template tail<3>();
}
/// MuJoCo free joint qvel = [v_WB_W; w_WB_B] (linear in World, angular in body) -> Keel's.
template <typename S>
inline Eigen::Matrix<S, 6, 1> baseVelocityMujocoToBody(const Matrix3<S>& R_WB, const Vector3<S>& v_WB_W,
                                                       const Vector3<S>& w_WB_B) {
  Eigen::Matrix<S, 6, 1> vb;
  vb.template head<3>() = R_WB.transpose() * v_WB_W;
  vb.template tail<3>() = w_WB_B;
  return vb;
}

}  // namespace keel::spatial
