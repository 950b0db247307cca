// Linearised Coulomb friction (inscribed square pyramid) and the unilateral / ramped normal-force
// bounds, five rows per point contact (the layout of shared/qp/FORMAT.md §5.1, rows 5c+0…5c+4):
//
//   ( t1 − μ' n)ᵀ f ≤ 0,  (−t1 − μ' n)ᵀ f ≤ 0,  ( t2 − μ' n)ᵀ f ≤ 0,  (−t2 − μ' n)ᵀ f ≤ 0,
//   f_lo ≤ nᵀ f ≤ f_hi,                                     μ' = μ/√2,  [t1 t2 n] = R_WC
//
// i.e. |f_t1|, |f_t2| ≤ μ/√2 · f_n: the pyramid whose four edges lie on the cone ‖f_t‖ = μ f_n
// (inscribed, so a force inside it never slips; Trinkle et al. 1997 / Stewart & Trinkle 1996
// polyhedral friction). f_lo = f_min (unilateral), f_hi the ramped cap (contact/contact_point.hpp).
// With the m-edge cone parameterisation (friction_cone.hpp) only the normal row is needed.
#pragma once

#include <cmath>

#include "keel/wbc/common.hpp"
#include "keel/wbc/contact/contact_set.hpp"

namespace keel::wbc {

/// Writes 5·NC rows (pyramid) or NC rows (normal bounds only, `normal_only`).
template <typename S, int NV, int NC>
struct FrictionPyramidConstraint {
  static constexpr int kRowsMax = 5 * NC;
  using Rows = ConstraintRows<S, kRowsMax, NV, 3 * NC>;

  template <int NG>
  void write(const ContactSet<S, NC, NG>& contacts, Rows& out, bool normal_only = false) const {
    // uses_v = false: formulations never read A_v (common.hpp), so it is not written here (it
    // stays as constructed, zero). Zeroing it (5·NC × NV, 11 kB for the G1) was 11.2 k of the
    // double-support tick's 470 k instructions.
    out.uses_v = false;
    out.uses_f = true;
    out.A_f.setZero();
    int r = 0;
    for (int c = 0; c < NC; ++c) {
      const ContactParams<S>& p = contacts.contact[c].params;
      const Eigen::Matrix<S, 3, 1> t1 = p.R_WC.col(0), t2 = p.R_WC.col(1), n = p.R_WC.col(2);
      if (!normal_only) {
        const S mu_p = p.mu / std::sqrt(S(2));
        const Eigen::Matrix<S, 3, 1> rows[4] = {t1 - mu_p * n, -t1 - mu_p * n, t2 - mu_p * n,
                                                -t2 - mu_p * n};
        for (int k = 0; k < 4; ++k, ++r) {
          out.A_f.template block<1, 3>(r, 3 * c) = rows[k].transpose();
          out.lower[r] = -kInf<S>;
          out.upper[r] = S(0);
        }
      }
      out.A_f.template block<1, 3>(r, 3 * c) = n.transpose();
      out.lower[r] = contacts.normalLower(c);
      out.upper[r] = contacts.normalUpper(c);
      ++r;
    }
    out.rows = r;
  }
};

}  // namespace keel::wbc
