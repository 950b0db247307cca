// Joint torque limits as rows in z (shared/qp/FORMAT.md §5.1 rows 40–68): the actuated rows of
// M v̇ + h = Sᵀτ + J_cᵀ f give τ = M_j v̇ + h_j − J_c,jᵀ f, so |τ| ≤ s·τ_max reads
//
//   −s τ_max − h_j ≤ M_j v̇ − J_c,jᵀ f ≤ s τ_max − h_j        (NJ rows).
#pragma once

#include "keel/wbc/common.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC>
struct TorqueLimitConstraint {
  static constexpr int kNj = NV - 6;
  static constexpr int kRowsMax = kNj;
  using Rows = ConstraintRows<S, kRowsMax, NV, 3 * NC>;
  S scale = S(1);  ///< s ∈ (0, 1]: fraction of the effort limit allowed

  /// effort[j]: τ_max,j [N·m] (kNj entries).
  template <class Data, class Effort>
  void write(const Data& data, const int* contact_frame, const Effort& effort, Rows& out) const {
    out.uses_v = true;
    out.uses_f = true;
    out.rows = kNj;
    out.A_v = data.M.template bottomRows<kNj>();
    for (int c = 0; c < NC; ++c)
      out.A_f.template block<kNj, 3>(0, 3 * c) =
          -data.J[contact_frame[c]].template block<3, kNj>(0, 6).transpose();
    for (int j = 0; j < kNj; ++j) {
      const S t = scale * S(effort[j]);
      out.lower[j] = -t - data.nle[6 + j];
      out.upper[j] = t - data.nle[6 + j];
    }
  }
};

}  // namespace keel::wbc
