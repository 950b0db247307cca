// Random states for the parity sweeps: a uniformly random unit quaternion (normalised 4-D
// Gaussian), base position in a 2 m box, joints uniform within their limits ([−π, π] when
// unlimited), velocities and accelerations uniform in [−scale, scale].
#pragma once

#include <cmath>
#include <random>

#include "keel_simbody/keel_state_map.hpp"

namespace keel::simbody {

/// One random (q, v, a) in Keel convention for `model`.
struct RandomState {
  VecX q, v, a;
};

/// @param lower, upper  joint limits (NJ) [rad or m]
/// @param vel_scale     bound on |v_k| [m/s, rad/s];  @param acc_scale bound on |a_k|
inline RandomState randomState(std::mt19937_64& rng, bool floating, const VecX& lower,
                               const VecX& upper, double vel_scale = 2.0, double acc_scale = 5.0) {
  const int nj = static_cast<int>(lower.size());
  const int nq = (floating ? 7 : 0) + nj, nv = (floating ? 6 : 0) + nj;
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  RandomState s;
  s.q.resize(nq);
  s.v.resize(nv);
  s.a.resize(nv);
  int jo = 0;
  if (floating) {
    for (int k = 0; k < 3; ++k) s.q[k] = U(rng);
    Eigen::Vector4d quat(N(rng), N(rng), N(rng), N(rng));
    quat.normalize();
    s.q.segment<4>(3) = quat;  // x, y, z, w
    jo = 7;
  }
  for (int j = 0; j < nj; ++j) {
    double lo = lower[j], hi = upper[j];
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      lo = -M_PI;
      hi = M_PI;
    }
    s.q[jo + j] = lo + (hi - lo) * 0.5 * (U(rng) + 1.0);
  }
  for (int k = 0; k < nv; ++k) s.v[k] = vel_scale * U(rng);
  for (int k = 0; k < nv; ++k) s.a[k] = acc_scale * U(rng);
  return s;
}

/// Joint limits of a UrdfSimbodyModel in Keel joint order.
inline void jointLimits(const UrdfSimbodyModel& model, VecX* lower, VecX* upper) {
  lower->resize(model.nj());
  upper->resize(model.nj());
  for (int j = 0; j < model.nj(); ++j) {
    (*lower)[j] = model.joints()[j].lower;
    (*upper)[j] = model.joints()[j].upper;
  }
}

/// max|x − ref| / max(1, max|ref|): the relative error norm used by every parity check.
template <typename A, typename B>
double relErr(const A& x, const B& ref) {
  const double scale = std::max(1.0, ref.cwiseAbs().maxCoeff());
  return (x - ref).cwiseAbs().maxCoeff() / scale;
}

}  // namespace keel::simbody
