// Joint-position limits as inequality rows on the joint accelerations v̇_j (NJ rows).
//
// Horizon form. With the acceleration held over a horizon h [s] (a constant-acceleration
// prediction), q_j(t + h) = q_j + q̇_j h + ½ q̈_j h², and q_lo ≤ q_j(t + h) ≤ q_hi reads
//
//   (2/h²) (q_lo − q_j − q̇_j h)  ≤  q̈_j  ≤  (2/h²) (q_hi − q_j − q̇_j h)
//
// (Rubrecht, Padois, Bidaud, de Broissia, "Motion safety and constraints compatibility for
// multibody robots", Autonomous Robots 32(3), 2012, §3; Del Prete, "Joint position and velocity
// bounds in discrete-time acceleration/torque control of robot manipulators", IEEE RA-L 3(1),
// 2018, eq. 6 — which shows the form alone is not viable for every state: a joint moving fast
// towards its limit may need more braking than the actuators give.) h ≫ dt spreads the braking
// over the horizon instead of demanding it within one tick; h = dt would be the one-step
// discrete bound, whose braking acceleration is 2/dt² times the distance (≈ 10⁶/s² at 1 kHz).
//
// Made always satisfiable on its own (a measured joint slightly outside its limits because the
// plant was pushed, or a joint moving too fast to stop within h):
//   1. q_j is clamped into [q_lo, q_hi] before use: outside a limit, the row then asks that the
//      joint stop moving further out within h (−2 q̇_j / h) and lets it come back;
//   2. the braking is capped: upper ≥ −a_max, lower ≤ +a_max (a_max [rad/s²]), so the row never
//      demands more than a_max of acceleration in either direction;
//   3. hence lower ≤ upper always (q_lo < q_hi and the cap keeps the interval non-empty).
// Row j: A_v = e_{6+j}ᵀ (one entry), A_f = 0. Joints with enabled[j] = false
// (or an infinite limit) get ±∞ bounds (the row stays, inactive: storage and row count fixed).
#pragma once

#include "keel/wbc/common.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC>
struct JointLimitConstraint {
  static constexpr int kNj = NV - 6;
  static constexpr int kRowsMax = kNj;
  using Rows = ConstraintRows<S, kRowsMax, NV, 3 * NC>;
  using VJ = Eigen::Matrix<S, kNj, 1>;

  bool enabled = true;
  S horizon = S(0.05);  ///< h [s], > 0
  S a_max = S(200);     ///< cap on the acceleration a row may demand [rad/s²], > 0
  S margin = S(0);      ///< the limits are shrunk by this much on each side [rad], ≥ 0
  bool joint_enabled[kNj > 0 ? kNj : 1];  ///< per joint (all true by default)

  // Diagnostics of the last write (for logs and tests).
  S max_excess = S(0);  ///< max_j distance of q_j outside [q_lo, q_hi] [rad] (0 when inside)
  int num_outside = 0;  ///< number of joints outside their limits

  JointLimitConstraint() {
    for (int j = 0; j < kNj; ++j) joint_enabled[j] = true;
  }

  /// q_j, qd_j: joint positions [rad] and rates [rad/s] (kNj each); lower/upper: the URDF
  /// limits [rad] (kNj entries each, ±∞ allowed).
  template <class VecQ, class VecQd, class Lim>
  void write(const VecQ& q_j, const VecQd& qd_j, const Lim& lower, const Lim& upper, Rows& out) {
    out.uses_v = true;
    out.uses_f = false;
    out.rows = enabled ? kNj : 0;
    max_excess = S(0);
    num_outside = 0;
    if (!enabled) return;
    const S h = horizon > S(0) ? horizon : S(0.05);
    const S k = S(2) / (h * h);
    out.A_v.setZero();
    for (int j = 0; j < kNj; ++j) {
      out.A_v(j, 6 + j) = S(1);
      const S lo = S(lower[j]) + margin, hi = S(upper[j]) - margin;
      const S qj = q_j[j], vj = qd_j[j];
      const S ex = qj > S(upper[j]) ? qj - S(upper[j]) : (qj < S(lower[j]) ? S(lower[j]) - qj : S(0));
      if (ex > S(0)) ++num_outside;
      if (ex > max_excess) max_excess = ex;
      if (!joint_enabled[j] || !(lo < hi)) {
        out.lower[j] = -kInf<S>;
        out.upper[j] = kInf<S>;
        continue;
      }
      const S qc = qj < lo ? lo : (qj > hi ? hi : qj);
      S l = std::isfinite(lo) ? k * (lo - qc - vj * h) : -kInf<S>;
      S u = std::isfinite(hi) ? k * (hi - qc - vj * h) : kInf<S>;
      if (l > a_max) l = a_max;
      if (u < -a_max) u = -a_max;
      out.lower[j] = l;
      out.upper[j] = u;
    }
  }
};

}  // namespace keel::wbc
