// Joint posture task: q̈_j = q̈_ref + K_p (q_ref − q_j) + K_d (q̇_ref − q̇_j)   (NJ rows, rad/s²),
// one weight per joint (0 switches a joint off).
#pragma once

#include "keel/wbc/common.hpp"

namespace keel::wbc {

template <typename S, int NV, int NF>
struct PostureTask {
  static constexpr int kNj = NV - 6;
  static constexpr int kRowsMax = kNj;
  using Rows = TaskRows<S, kRowsMax, NV, NF>;
  using VJ = Eigen::Matrix<S, kNj, 1>;

  bool enabled = true;
  VJ weight = VJ::Ones();
  VJ kp = VJ::Constant(S(50)), kd = VJ::Constant(S(14.14));  ///< [1/s²], [1/s]
  VJ q_ref = VJ::Zero(), qd_ref = VJ::Zero(), qdd_ref = VJ::Zero();

  bool referencesFinite() const { return allFinite(q_ref) && allFinite(qd_ref) && allFinite(qdd_ref); }

  /// q_j, qd_j: joint positions [rad] and rates [rad/s] (NJ each).
  template <class VecQ, class VecQd>
  void write(const VecQ& q_j, const VecQd& qd_j, Rows& out) const {
    out.uses_v = true;
    out.uses_f = false;
    out.rows = kNj;
    out.A_v.template leftCols<NV - kNj>().setZero();  // [0 | I], each entry written once
    out.A_v.template rightCols<kNj>().setIdentity();
    out.selects_v = NV - kNj;  // row i selects joint i (common.hpp, TaskRows::selects_v)
    out.b = qdd_ref + kp.cwiseProduct(q_ref - q_j) + kd.cwiseProduct(qd_ref - qd_j);
    out.weight = weight;
  }
};

}  // namespace keel::wbc
