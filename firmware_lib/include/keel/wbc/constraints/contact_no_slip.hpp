// Contact rows per group (foot), fixed in number whatever the contact state:
//
// In contact — no slip (rigid contact, zero acceleration of the contact frame; Sentis & Khatib
//   2005; Herzog et al. 2016 eq. 4):   J_g v̇ + J̇_g v = −K_d J_g v   (dim_g rows; K_d = 0 is the
//   exact condition, K_d > 0 damps residual contact velocity).
//   G1: dim 6 on the sole frame — one 6-D condition per rigid foot keeps A_eq full row rank,
//   where 4 point conditions (12 rows, rank 6) would not. TRON1: dim 3 on the point.
//
// Partly in contact (dim-6 groups; points detached by the contact estimator or switched off one
// by one), with k of the group's points in contact — the rows are the independent conditions of
// the contact that remains, so A_eq keeps full row rank:
//   k ≥ 3  the foot is held flat: the 6 sole-frame rows above (G1's sole points are the corners
//          of a rectangle, so any 3 are non-collinear);
//   k = 2  the foot pivots on the edge a–b (e = unit edge direction): no slip of point a,
//          J_a,lin v̇ + J̇_a,lin v = 0 (3 rows), and no rotation about the two axes n_1, n_2 ⊥ e,
//          n_iᵀ (J_ω v̇ + J̇_ω v) = 0 (2 rows; J_ω the foot's angular Jacobian, the same for every
//          frame of the foot) — rotation about the edge is free (5 rows);
//   k = 1  the foot pivots on point a: J_a,lin v̇ + J̇_a,lin v = 0 (3 rows), rotation free.
// The points not in contact get f = 0 from their bounds (ContactSet::normalUpper = 0). With
// K_d > 0 the same damping term −K_d (row · v) is added to every row.
//
// Not in contact — zero-wrench rows (shared/qp/FORMAT.md §5.1): W_g f_g = 0 with
//   W_g = [ Σ_c f_c ; Σ_c (p_c − p_g) × f_c ]  (the group's wrench about its frame origin, in W;
//   for dim 3 only the force part). Together with f_z ≥ 0 and the friction rows they force every
//   force of the group to zero without changing any dimension (f_z ≥ 0 and Σ f_z = 0 ⇒ f_z = 0,
//   then friction ⇒ f_t = 0; with the cone, β ≥ 0 and Σ β = 0 ⇒ β = 0).
#pragma once

#include <cmath>

#include "keel/wbc/common.hpp"
#include "keel/wbc/contact/contact_set.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC, int NG>
struct ContactNoSlipConstraint {
  static constexpr int kRowsMax = 6 * NG;
  using Rows = ConstraintRows<S, kRowsMax, NV, 3 * NC>;
  S kd = S(0);  ///< contact-velocity damping K_d [1/s]

  // Layout of the last write, per group g (for formulations that treat the rows by kind: the
  // prioritised projections take the no-slip rows as the contact task and keep the zero-wrench
  // rows as constraints, formulations/task_stack.hpp):
  int group_row0[NG > 0 ? NG : 1] = {};     ///< first row of group g
  int group_rows[NG > 0 ? NG : 1] = {};     ///< its number of rows (dim, 5 or 3)
  bool group_motion[NG > 0 ? NG : 1] = {};  ///< true: no-slip rows on v̇; false: zero-wrench rows on f

  template <class Data, class VecV>
  void write(const Data& data, const VecV& v, const ContactSet<S, NC, NG>& contacts, Rows& out) {
    out.uses_v = true;
    out.uses_f = true;
    int r = 0;
    for (int g = 0; g < NG; ++g) {
      const int dim = contacts.group_dim[g] == 3 ? 3 : 6;
      const int fg = contacts.group_frame[g];
      out.A_f.middleRows(r, dim).setZero();
      int down[NC > 0 ? NC : 1];
      int k = 0;
      for (int c = 0; c < NC; ++c)
        if (contacts.group_of[c] == g && contacts.contact[c].inContact()) down[k++] = c;
      int rows_g = dim;
      if (k > 0 && (dim == 3 || k >= 3)) {
        out.A_v.middleRows(r, dim) = data.J[fg].topRows(dim);  // every entry of the rows written
        out.lower.segment(r, dim) =
            -data.Jdot_v[fg].head(dim) - kd * (data.J[fg].topRows(dim) * v);
      } else if (k > 0) {
        // pivot point a (k = 1) or edge a–b (k = 2): 3 linear rows at a
        const int fa = contacts.contact_frame[down[0]];
        out.A_v.template middleRows<3>(r) = data.J[fa].template topRows<3>();
        out.lower.template segment<3>(r) =
            -data.Jdot_v[fa].template head<3>() - kd * (data.J[fa].template topRows<3>() * v);
        rows_g = 3;
        if (k == 2) {
          const Eigen::Matrix<S, 3, 1> d = data.p_WF[contacts.contact_frame[down[1]]] - data.p_WF[fa];
          const S len = d.norm();
          if (len > S(1e-6)) {
            const Eigen::Matrix<S, 3, 1> e = d / len;
            // n_1 ⊥ e: e × (the unit axis least aligned with e), n_2 = e × n_1
            Eigen::Matrix<S, 3, 1> ax = Eigen::Matrix<S, 3, 1>::Zero();
            int imin = 0;
            for (int i = 1; i < 3; ++i)
              if (std::abs(e[i]) < std::abs(e[imin])) imin = i;
            ax[imin] = S(1);
            const Eigen::Matrix<S, 3, 1> n1 = (skew<S>(e) * ax).normalized();
            const Eigen::Matrix<S, 3, 1> n2 = skew<S>(e) * n1;
            const Eigen::Matrix<S, 3, 1> ns[2] = {n1, n2};
            for (int i = 0; i < 2; ++i) {
              out.A_v.row(r + 3 + i) = ns[i].transpose() * data.J[fg].template bottomRows<3>();
              out.lower[r + 3 + i] = -ns[i].dot(data.Jdot_v[fg].template tail<3>()) -
                                     kd * (out.A_v.row(r + 3 + i) * v).value();
            }
            rows_g = 5;
          }
        }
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
      out.upper.segment(r, rows_g) = out.lower.segment(r, rows_g);
      group_row0[g] = r;
      group_rows[g] = rows_g;
      group_motion[g] = k > 0;
      r += rows_g;
    }
    out.rows = r;
  }
};

}  // namespace keel::wbc
