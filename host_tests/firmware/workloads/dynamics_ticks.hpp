// Workload: the generated rigid-body dynamics `update()` (codegen/README.md) on a fixed sequence
// of states, one call per tick, as the controller runs it. Shared by the robot images through a
// small traits struct (the generated robots live in different namespaces).
//
// States: integer-LCG driven (exact, identical on every target): base position near standing
// height, a random unit quaternion (normalised with sqrt, which is correctly rounded), joint
// angles uniform inside [kPosLower, kPosUpper], velocities uniform in +-2 (rad/s, m/s).
//
// Reported per image:
//   hash dyn         FNV-1a of every output of update() (M, nle, g, J, Jdot_v, com, Jcom,
//                    Jcom_dot_v, Ag, Ag_dot_v, hg, R_WF, p_WF): bitwise equal on every target
//                    (the generated code calls keel::math::sinCos, basic operations only).
//   close <block>    sum of |x| over each output block, compared within CLOSE_ULPS (default
//                    4096 ulp = 9.1e-13 relative): kept as a readable per-block figure.
//   status           1 unless, at every state, M(0,0) equals the total mass to 1e-12 (in the
//                    base-frame convention the linear-linear block is m I) and M is symmetric
//                    positive definite (LDL^T succeeds with positive pivots).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>

#include "replay.hpp"

namespace keel::firmware {

/// Numerical Recipes LCG; next() in [-1, 1) with 31 exact bits.
struct DynLcg {
  std::uint32_t s;
  double next() {
    s = s * 1664525u + 1013904223u;
    return static_cast<double>(static_cast<std::int32_t>(s)) / 2147483648.0;
  }
};

template <typename Derived>
double absSum(const Eigen::MatrixBase<Derived>& m) {
  double s = 0.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) s += (m.coeff(i, j) < 0 ? -m.coeff(i, j) : m.coeff(i, j));
  return s;
}

/// Runs kTicks update() calls for Robot (traits: Data, Q, V, kNq, kNv, kNj, kNumFrames,
/// totalMass(), lower(i), upper(i), update(d, q, v)) with static workspace @p d.
template <typename Robot, int kTicks>
int runDynamicsTicks(Replay& r, typename Robot::Data& d, std::uint32_t seed) {
  DynLcg rng{seed};
  typename Robot::Q q;
  typename Robot::V v;
  int status = 0;
  double sums[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int t = 0; t < kTicks; ++t) {
    q[0] = 0.1 * rng.next();
    q[1] = 0.1 * rng.next();
    q[2] = 0.75 + 0.05 * rng.next();
    double quat[4], n2 = 0.0;
    for (double& c : quat) {
      c = rng.next();
      n2 += c * c;
    }
    const double inv = 1.0 / std::sqrt(n2);
    for (int i = 0; i < 4; ++i) q[3 + i] = quat[i] * inv;  // x, y, z, w (conventions.hpp)
    for (int j = 0; j < Robot::kNj; ++j) {
      const double lo = Robot::lower(j), hi = Robot::upper(j);
      q[7 + j] = lo + (hi - lo) * (0.5 + 0.5 * rng.next());
    }
    for (int i = 0; i < Robot::kNv; ++i) v[i] = 2.0 * rng.next();

    r.tickBegin();
    Robot::update(d, q, v);
    r.tickEnd();

    // Independent sanity checks (status), then the outputs.
    const double m = Robot::totalMass();
    const double dm = d.M(0, 0) - m;
    if (!((dm < 0 ? -dm : dm) <= 1e-12 * m)) status = 1;
    if (!(d.M - d.M.transpose()).isZero(1e-12 * d.M.cwiseAbs().maxCoeff())) status = 1;
    // Factor a copy: update() does not rewrite the structural zeros of M, J and Ag (it relies on
    // Data() having zeroed them), so the outputs in Data must never be modified in place.
    static Eigen::Matrix<double, Robot::kNv, Robot::kNv> Mf;
    Mf = d.M;
    Eigen::LDLT<Eigen::Ref<Eigen::Matrix<double, Robot::kNv, Robot::kNv>>> ldlt(Mf);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) status = 1;

    r.hash("dyn", d.M);
    r.hash("dyn", d.nle);
    r.hash("dyn", d.g);
    for (int f = 0; f < Robot::kNumFrames; ++f) {
      r.hash("dyn", d.J[f]);
      r.hash("dyn", d.Jdot_v[f]);
      r.hash("dyn", d.R_WF[f]);
      r.hash("dyn", d.p_WF[f]);
    }
    r.hash("dyn", d.com);
    r.hash("dyn", d.Jcom);
    r.hash("dyn", d.Jcom_dot_v);
    r.hash("dyn", d.Ag);
    r.hash("dyn", d.Ag_dot_v);
    r.hash("dyn", d.hg);
    sums[0] += absSum(d.M);
    sums[1] += absSum(d.nle);
    sums[2] += absSum(d.g);
    for (int f = 0; f < Robot::kNumFrames; ++f) {
      sums[3] += absSum(d.J[f]);
      sums[4] += absSum(d.Jdot_v[f]);
    }
    sums[5] += absSum(d.Ag);
    sums[6] += absSum(d.Ag_dot_v);
    sums[7] += absSum(d.com);
  }
  const char* names[8] = {"dyn_M", "dyn_nle", "dyn_g", "dyn_J", "dyn_Jdot_v", "dyn_Ag", "dyn_Ag_dot_v", "dyn_com"};
  for (int i = 0; i < 8; ++i) r.close(names[i], sums[i]);
  r.value("dyn_M00", d.M(0, 0));
  return status;
}

}  // namespace keel::firmware
