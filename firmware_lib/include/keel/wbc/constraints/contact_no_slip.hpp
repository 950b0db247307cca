// Contact rows per group (foot), fixed in number whatever the contact state:
//
// In contact — no slip (rigid contact, zero acceleration of the contact frame; Sentis & Khatib
//   2005; Herzog et al. 2016 eq. 4):   J_g v̇ + J̇_g v = −K_d J_g v   (dim_g rows; K_d = 0 is the
//   exact condition, K_d > 0 damps residual contact velocity).
//   G1: dim 6 on the sole frame — one 6-D condition per rigid foot keeps A_eq full row rank,
//   where 4 point conditions (12 rows, rank 6) would not. TRON1: dim 3 on the point.
//
// Not in contact — zero-wrench rows (shared/qp/FORMAT.md §5.1): W_g f_g = 0 with
//   W_g = [ Σ_c f_c ; Σ_c (p_c − p_g) × f_c ]  (the group's wrench about its frame origin, in W;
//   for dim 3 only the force part). Together with f_z ≥ 0 and the friction rows they force every
//   force of the group to zero without changing any dimension (f_z ≥ 0 and Σ f_z = 0 ⇒ f_z = 0,
//   then friction ⇒ f_t = 0; with the cone, β ≥ 0 and Σ β = 0 ⇒ β = 0).
#pragma once

#include "keel/wbc/common.hpp"
#include "keel/wbc/contact/contact_set.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC, int NG>
struct ContactNoSlipConstraint {
  static constexpr int kRowsMax = 6 * NG;
  using Rows = ConstraintRows<S, kRowsMax, NV, 3 * NC>;
  S kd = S(0);  ///< contact-velocity damping K_d [1/s]

  template <class Data, class VecV>
  void write(const Data& data, const VecV& v, const ContactSet<S, NC, NG>& contacts,
             Rows& out) const {
    out.uses_v = true;
    out.uses_f = true;
    int r = 0;
    for (int g = 0; g < NG; ++g) {
      const int dim = contacts.group_dim[g] == 3 ? 3 : 6;
      const int fg = contacts.group_frame[g];
      out.A_f.middleRows(r, dim).setZero();
      if (contacts.groupInContact(g)) {
        out.A_v.middleRows(r, dim) = data.J[fg].topRows(dim);  // every entry of the rows written
        out.lower.segment(r, dim) =
            -data.Jdot_v[fg].head(dim) - kd * (data.J[fg].topRows(dim) * v);
      } else {
        out.A_v.middleRows(r, dim).setZero();
        for (int c = 0; c < NC; ++c) {
          if (contacts.group_of[c] != g) continue;
          out.A_f.template block<3, 3>(r, 3 * c).setIdentity();
          if (dim == 6) {
            const Eigen::Matrix<S, 3, 1> d = data.p_WF[contacts.contact_frame[c]] - data.p_WF[fg];
            out.A_f.template block<3, 3>(r + 3, 3 * c) = skew<S>(d);
          }
        }
        out.lower.segment(r, dim).setZero();
      }
      out.upper.segment(r, dim) = out.lower.segment(r, dim);
      r += dim;
    }
    out.rows = r;
  }
};

}  // namespace keel::wbc
