// Uniform access to a generated robot (keel::<robot>) for typed tests and benchmarks.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "keel/spatial/floating_base.hpp"

#define KEEL_ROBOT_TRAITS(Name, ns)                                                                  \
  struct Name {                                                                                      \
    static constexpr const char* kName = #ns;                                                        \
    static constexpr int kNq = keel::ns::kNq, kNv = keel::ns::kNv, kNj = keel::ns::kNj;              \
    static constexpr int kNumFrames = keel::ns::OpFrame::kCount;                                     \
    static constexpr int kNumLinks = keel::ns::kNumLinks;                                            \
    static constexpr bool kFloating = keel::ns::kFloatingBase;                                       \
    static constexpr double kTotalMass = keel::ns::kTotalMass;                                       \
    template <typename S>                                                                            \
    using Data = keel::ns::Data<S>;                                                                  \
    using Q = keel::ns::ConfigVector<double>;                                                        \
    using V = keel::ns::TangentVector<double>;                                                       \
    static const double* posLower() { return keel::ns::kPosLower; }                                  \
    static const double* posUpper() { return keel::ns::kPosUpper; }                                  \
    static const double* armature() { return keel::ns::kArmature; }                                  \
    static const char* frameName(int f) { return keel::ns::kOpFrameNames[f]; }                       \
    template <typename D, typename... A>                                                             \
    static void forwardKinematics(D& d, const A&... a) { keel::ns::forwardKinematics(d, a...); }     \
    template <typename D, typename... A>                                                             \
    static void frameJacobians(D& d, const A&... a) { keel::ns::frameJacobians(d, a...); }           \
    template <typename D, typename... A>                                                             \
    static void frameJacobianDrifts(D& d, const A&... a) { keel::ns::frameJacobianDrifts(d, a...); } \
    using FrameId = keel::ns::OpFrame::Id;                                                           \
    template <typename D, typename... A>                                                             \
    static void frameJacobiansOf(D& d, const A&... a) { keel::ns::frameJacobiansOf(d, a...); }       \
    template <typename D, typename... A>                                                             \
    static void frameJacobianDriftsOf(D& d, const A&... a) { keel::ns::frameJacobianDriftsOf(d, a...); } \
    template <typename D, typename... A>                                                             \
    static void crba(D& d, const A&... a) { keel::ns::crba(d, a...); }                               \
    template <typename D, typename... A>                                                             \
    static void nonLinearEffects(D& d, const A&... a) { keel::ns::nonLinearEffects(d, a...); }       \
    template <typename D, typename... A>                                                             \
    static void gravity(D& d, const A&... a) { keel::ns::gravity(d, a...); }                         \
    template <typename D, typename QQ, typename VV, typename T>                                      \
    static void rnea(D& d, const QQ& q, const VV& v, const VV& a, T& tau) {                          \
      keel::ns::rnea(d, q, v, a, tau);                                                               \
    }                                                                                                \
    template <typename D, typename... A>                                                             \
    static void centerOfMass(D& d, const A&... a) { keel::ns::centerOfMass(d, a...); }               \
    template <typename D, typename... A>                                                             \
    static void centerOfMassDrift(D& d, const A&... a) { keel::ns::centerOfMassDrift(d, a...); }     \
    template <typename D, typename... A>                                                             \
    static void centroidalMomentum(D& d, const A&... a) { keel::ns::centroidalMomentum(d, a...); }   \
    template <typename D, typename... A>                                                             \
    static void centroidalMap(D& d, const A&... a) { keel::ns::centroidalMap(d, a...); }             \
    template <typename D, typename... A>                                                             \
    static void update(D& d, const A&... a) { keel::ns::update(d, a...); }                           \
  }

namespace keel::test {

/// Random floating-base state: position in [-1, 1]^3, uniform unit quaternion, joints uniform
/// within their limits ([-pi, pi] when unbounded), v and a uniform in [-vmax, vmax].
template <typename R>
struct RandomStates {
  explicit RandomStates(unsigned seed) : rng(seed) {}
  std::mt19937_64 rng;
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  typename R::Q q() {
    typename R::Q q;
    int j0 = 0;
    if (R::kFloating) {
      for (int k = 0; k < 3; ++k) q[k] = uni(-1, 1);
      std::normal_distribution<double> n(0, 1);
      Eigen::Vector4d quat(n(rng), n(rng), n(rng), n(rng));
      quat.normalize();
      q.template segment<4>(3) = quat;
      j0 = 7;
    }
    for (int j = 0; j < R::kNj; ++j) {
      double lo = R::posLower()[j], hi = R::posUpper()[j];
      if (!std::isfinite(lo) || !std::isfinite(hi)) lo = -M_PI, hi = M_PI;
      q[j0 + j] = uni(lo, hi);
    }
    return q;
  }
  typename R::V v(double vmax) {
    typename R::V v;
    for (int k = 0; k < R::kNv; ++k) v[k] = uni(-vmax, vmax);
    return v;
  }
};

/// q (+) v t for the robot's layout.
template <typename R>
typename R::Q integrate(const typename R::Q& q, const typename R::V& v, double t) {
  if constexpr (R::kFloating) {
    return keel::spatial::integrate<double, R::kNq, R::kNv>(q, v, t);
  } else {
    return q + v * t;
  }
}

/// Rotation vector of R_a R_b^T (small-angle log via the quaternion).
inline Eigen::Vector3d rotationDifference(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  return keel::spatial::quaternionLog<double>(Eigen::Quaterniond(Ra * Rb.transpose()));
}

}  // namespace keel::test
