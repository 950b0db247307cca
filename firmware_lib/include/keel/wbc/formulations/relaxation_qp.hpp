// The relaxation QP of WBIC / WBLC (Kim et al. 2019, 2020): the projected command q̈_cmd is
// corrected by δ on its first ND coordinates (ND = 6: the floating base, WBIC; ND = NV: all, WBLC),
//
//   v̇ = q̈_cmd + [δ; 0],     z = [ δ (ND) ; f (3·NC, world-frame point forces) ],
//
// and the controller's constraint rows lower ≤ A_v v̇ + A_f f ≤ upper become rows in z:
//   lower − A_v q̈_cmd ≤ A_v[:, :ND] δ + A_f f ≤ upper − A_v q̈_cmd.
// The cost is ½zᵀHz + gᵀz: diagonal weights on δ and on f − f_ref, plus (WBLC) least-squares rows.
#pragma once

#include <keel/qp/types.hpp>

#include "keel/wbc/common.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC, int ND, int NEqMax, int NInMax>
struct RelaxationQp {
  static constexpr int kNf = 3 * NC;
  static constexpr int kNz = ND + kNf;
  using Problem = keel::qp::Problem<S, kNz, NEqMax, NInMax>;
  using VecV = Eigen::Matrix<S, NV, 1>;

  /// Zero cost, no rows, free bounds.
  static void begin(Problem& p) {
    p.n = kNz;
    p.n_eq = p.n_in = 0;
    p.H.setZero();
    p.g.setZero();
    p.lb.setConstant(-kInf<S>);
    p.ub.setConstant(kInf<S>);
  }
  /// w_d ‖δ‖² + w_f ‖f − f_ref‖² (as ½zᵀHz + gᵀz, constant dropped).
  template <class VecF>
  static void addDiagonalCost(S w_d, S w_f, const VecF& f_ref, Problem& p) {
    for (int i = 0; i < ND; ++i) p.H(i, i) += S(2) * w_d;
    for (int i = 0; i < kNf; ++i) {
      p.H(ND + i, ND + i) += S(2) * w_f;
      p.g[ND + i] -= S(2) * w_f * f_ref[i];
    }
  }
  /// Σ_i w_i (A_v,i v̇ − b_i)² over rows with use[i], in z (A_v only: a motion cost).
  template <class MatA, class VecB, class Use>
  static void addMotionCost(const MatA& A_v, const VecB& b, int rows, const Use& use, S w,
                            const VecV& qdd_cmd, Problem& p) {
    for (int i = 0; i < rows; ++i) {
      if (!use[i]) continue;
      const S r = b[i] - (A_v.row(i) * qdd_cmd).value();
      for (int x = 0; x < ND; ++x) {
        const S ax = S(2) * w * A_v(i, x);
        if (ax == S(0)) continue;
        p.g[x] -= ax * r;
        for (int y = 0; y < ND; ++y) p.H(x, y) += ax * A_v(i, y);
      }
    }
  }
  /// Rows [row0, row0 + count) of c (ConstraintRows) as equalities (uses lower). False on overflow.
  template <class Rows>
  static bool addEquality(const Rows& c, int row0, int count, const VecV& qdd_cmd, Problem& p) {
    if (p.n_eq + count > NEqMax) return false;
    for (int i = 0; i < count; ++i) {
      mapRow(c, row0 + i, p.A_eq, p.n_eq);
      p.b_eq[p.n_eq] = c.lower[row0 + i] - (c.uses_v ? (c.A_v.row(row0 + i) * qdd_cmd).value() : S(0));
      ++p.n_eq;
    }
    return true;
  }
  template <class Rows>
  static bool addInequality(const Rows& c, const VecV& qdd_cmd, Problem& p) {
    if (p.n_in + c.rows > NInMax) return false;
    for (int i = 0; i < c.rows; ++i) {
      mapRow(c, i, p.C, p.n_in);
      const S s = c.uses_v ? (c.A_v.row(i) * qdd_cmd).value() : S(0);
      p.l[p.n_in] = c.lower[i] - s;
      p.u[p.n_in] = c.upper[i] - s;
      ++p.n_in;
    }
    return true;
  }
  /// v̇ = q̈_cmd + [δ; 0], f from z.
  template <class VecZ, class VecVd, class VecF>
  static void split(const VecZ& z, const VecV& qdd_cmd, VecVd& vdot, VecF& f) {
    vdot = qdd_cmd;
    vdot.template head<ND>() += z.template head<ND>();
    f = z.template segment<kNf>(ND);
  }

 private:
  template <class Rows, class Mat>
  static void mapRow(const Rows& c, int i, Mat& A, int row) {
    if (c.uses_v)
      A.row(row).template head<ND>() = c.A_v.row(i).template head<ND>();
    else
      A.row(row).template head<ND>().setZero();
    if (c.uses_f)
      A.row(row).template segment<kNf>(ND) = c.A_f.row(i);
    else
      A.row(row).template segment<kNf>(ND).setZero();
  }
};

}  // namespace keel::wbc
