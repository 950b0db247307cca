// Weighted whole-body QP (one level; Abe, da Silva & Popović, "Multiobjective control with
// frictional contacts", SCA 2007; Salini, Padois & Bidaud, "Synthesis of complex humanoid
// whole-body behavior", ICRA 2011; the formulation of shared/qp/FORMAT.md §6.1):
//
//   minimise   Σ_k Σ_i w_ki (A_ki z_f − b_ki)²  +  w_v ‖v̇‖² + w_f ‖x_f‖²
//   subject to the equality and inequality rows of the constraints,
//
// expanded to the keel::qp::Problem form ½ zᵀHz + gᵀz with H = 2 Σ Aᵀ W A + 2 diag(w),
// g = −2 Σ Aᵀ W b (the constant term dropped).
//
// Variables z = [ v̇ (NV) ; x_f ], and the force model maps the force-space columns of every row:
//   DirectForce:  x_f = f (3 per contact),                f = x_f
//   EdgeCone<m>:  x_f = β (m per contact, lb = 0),        f_c = U_c β_c (friction_cone.hpp)
// so tasks and constraints are written once in z_f = [v̇; f] (common.hpp) and never see the model.
//
// How another formulation plugs in: it consumes the same TaskRows / ConstraintRows through the
// same calls (begin, addTask, addRegularisation, addEquality, addInequality, finish). A hierarchical QP
// (Kanoun et al. 2011; Escande, Mansard & Wieber 2014) keeps rows per priority level and solves one
// QP per level with the previous optima as equalities; WBIC (Kim et al. 2019) projects the tasks
// through null spaces before a small QP on the floating-base and reaction-force relaxation; a
// momentum-based controller (Lee & Goswami 2012) solves for f from the momentum rows first. All
// use the rows as written here.
#pragma once

#include <keel/qp/types.hpp>

#include "keel/wbc/common.hpp"
#include "keel/wbc/constraints/friction_cone.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC, class ForceModel, int NEqMax, int NInMax>
class WeightedFormulation {
 public:
  static constexpr int kNf = 3 * NC;                       ///< force-space columns
  static constexpr int kK = ForceModel::kCoords;           ///< variables per contact
  static constexpr int kNz = NV + kK * NC;                 ///< QP variables
  using Problem = keel::qp::Problem<S, kNz, NEqMax, NInMax>;
  using VecZ = Eigen::Matrix<S, kNz, 1>;
  using MapU = Eigen::Matrix<S, 3, kK>;

  /// Force model of contact c: U_c (3×K), f_c = U_c x_c. Identity for DirectForce. Call when μ or
  /// the contact frame changes (setConeEdges).
  MapU U[NC];

  WeightedFormulation() {
    for (int c = 0; c < NC; ++c) {
      U[c].setZero();
      if (ForceModel::kDirect) U[c].template leftCols<3>().setIdentity();
    }
  }
  /// EdgeCone only: U_c = R_WC [u_1 … u_m] from μ_c and the contact frame (friction_cone.hpp).
  void setConeEdges(int c, S mu, const Eigen::Matrix<S, 3, 3>& R_WC) {
    if (!ForceModel::kDirect) U[c] = frictionConeEdges<S, kK>(mu, R_WC);
  }

  /// Start assembling a problem: zero cost, no rows, bounds ±∞ (β ≥ 0 for the cone).
  /// Only H's upper triangle is zeroed (kNz(kNz+1)/2 entries, one contiguous column segment
  /// each): the tasks accumulate into it and finish() overwrites the lower triangle from it.
  void begin(Problem& p) const {
    p.n = kNz;
    p.n_eq = 0;
    p.n_in = 0;
    for (int j = 0; j < kNz; ++j) p.H.col(j).head(j + 1).setZero();
    p.g.setZero();
    p.lb.setConstant(-kInf<S>);
    p.ub.setConstant(kInf<S>);
    if (!ForceModel::kDirect) p.lb.template tail<kK * NC>().setZero();
  }

  /// Add Σ_i w_i (A_i z_f − b_i)² to the cost: per row, the mapped row a = [A_v | A_f U] is
  /// gathered with its non-zero pattern and H += 2 w a aᵀ (upper triangle only, column by
  /// column: H(idx[y], idx[x]) for y ≤ x walks down column idx[x], where the lower triangle
  /// walked along a row, one column stride per entry; finish() mirrors it), g −= 2 w b a.
  /// Bitwise the same H as the lower-triangle order (each entry gets the same additions in the
  /// same order). Cost O(nnz²) per row (a
  /// posture row has one non-zero), stack O(kNz), no temporaries. Rows with the selection hint
  /// (TaskRows::selects_v ≥ 0: row i is A_v(i, k) e_kᵀ, k = selects_v + i) are not scanned: the
  /// one entry is read and added with the same operations as the general path (bitwise the same
  /// H and g); the G1 posture task's 29 rows × 35 columns of scan (~6 k instructions a tick).
  template <int R>
  void addTask(const TaskRows<S, R, NV, kNf>& t, Problem& p) const {
    S a[kNz];
    int idx[kNz];
    const bool selection = t.selects_v >= 0 && t.uses_v && !t.uses_f;
    for (int i = 0; i < t.rows; ++i) {
      const S w = t.weight[i];
      if (!(w > S(0))) continue;
      if (selection) {
        const int k = t.selects_v + i;
        const S ak = t.A_v(i, k);
        if (ak != S(0)) {
          const S ax = (S(2) * w) * ak;
          p.g[k] -= ax * t.b[i];
          p.H(k, k) += ax * ak;
        }
        continue;
      }
      int nnz = 0;
      if (t.uses_v)
        for (int k = 0; k < NV; ++k)
          if (t.A_v(i, k) != S(0)) {
            a[nnz] = t.A_v(i, k);
            idx[nnz++] = k;
          }
      if (t.uses_f)
        for (int c = 0; c < NC; ++c)
          for (int e = 0; e < kK; ++e) {
            const S val = ForceModel::kDirect ? t.A_f(i, 3 * c + e)
                                              : (t.A_f.template block<1, 3>(i, 3 * c) * U[c].col(e)).value();
            if (val != S(0)) {
              a[nnz] = val;
              idx[nnz++] = NV + kK * c + e;
            }
          }
      const S tw = S(2) * w;
      for (int x = 0; x < nnz; ++x) {
        const S ax = tw * a[x];
        p.g[idx[x]] -= ax * t.b[i];
        S* __restrict Hx = &p.H(0, idx[x]);  // column idx[x]; idx increasing: upper triangle
        for (int y = 0; y <= x; ++y) Hx[idx[y]] += ax * a[y];
      }
    }
  }

  /// Complete the cost: copy H's upper triangle to its lower triangle (H exactly symmetric;
  /// the QP reads the lower one).
  void finish(Problem& p) const {
    for (int j = 0; j < kNz; ++j)
      for (int i = j + 1; i < kNz; ++i) p.H(i, j) = p.H(j, i);
  }

  /// Add w_v ‖v̇‖² + w_f ‖x_f‖² (diagonal).
  void addRegularisation(S w_v, S w_f, Problem& p) const {
    for (int i = 0; i < NV; ++i) p.H(i, i) += S(2) * w_v;
    for (int i = NV; i < kNz; ++i) p.H(i, i) += S(2) * w_f;
  }

  /// Add Σ_c w_c ‖(I − n_c n_cᵀ) f_c‖² (regularisation.hpp, load-shared tangential term):
  /// w[c] ≥ 0 per point (0 skips it), n[c] the unit contact normal in W. DirectForce only (the
  /// force variables are f); upper triangle (finish() mirrors it). For n = e_z the block is
  /// diag(w, w, 0), so H keeps its diagonal force block (solver.hpp (1)).
  void addTangentialShare(const S (&w)[NC], const Eigen::Matrix<S, 3, 1> (&n)[NC], Problem& p) const {
    static_assert(ForceModel::kDirect, "the tangential share acts on point forces f");
    for (int c = 0; c < NC; ++c) {
      if (!(w[c] > S(0))) continue;
      const int o = NV + 3 * c;
      for (int j = 0; j < 3; ++j)
        for (int i = j; i < 3; ++i) {
          const S P_ij = (i == j ? S(1) : S(0)) - n[c][i] * n[c][j];
          if (P_ij != S(0)) p.H(o + j, o + i) += S(2) * w[c] * P_ij;
        }
    }
  }

  /// Add Σ_c w_c ‖x_c‖² over each contact's force variables x_c (kK of them; w[c] ≥ 0, 0 skips
  /// it): diagonal, so H keeps its diagonal force block. The momentum-based policy's load-shared
  /// term on the cone-edge intensities (momentum_policy.hpp).
  void addForceDiagonal(const S (&w)[NC], Problem& p) const {
    for (int c = 0; c < NC; ++c) {
      if (!(w[c] > S(0))) continue;
      for (int e = 0; e < kK; ++e) p.H(NV + kK * c + e, NV + kK * c + e) += S(2) * w[c];
    }
  }

  /// Append rows as equalities A z = lower (lower = upper). False if capacity is exceeded.
  template <int R>
  bool addEquality(const ConstraintRows<S, R, NV, kNf>& c, Problem& p) const {
    const int r = c.rows;
    if (p.n_eq + r > NEqMax) return false;
    if (r == 0) return true;
    mapRows(c, p.A_eq, p.n_eq);  // written in place: no row-block copy on the stack
    p.b_eq.segment(p.n_eq, r) = c.lower.head(r);
    p.n_eq += r;
    return true;
  }

  /// Append rows as inequalities lower ≤ A z ≤ upper. False if capacity is exceeded.
  template <int R>
  bool addInequality(const ConstraintRows<S, R, NV, kNf>& c, Problem& p) const {
    const int r = c.rows;
    if (p.n_in + r > NInMax) return false;
    if (r == 0) return true;
    mapRows(c, p.C, p.n_in);
    p.l.segment(p.n_in, r) = c.lower.head(r);
    p.u.segment(p.n_in, r) = c.upper.head(r);
    p.n_in += r;
    return true;
  }

  /// Split a solution: v̇ (NV) and the world-frame point forces f (3·NC).
  template <class VecVd, class VecF>
  void split(const VecZ& z, VecVd& vdot, VecF& f) const {
    vdot = z.template head<NV>();
    for (int c = 0; c < NC; ++c) f.template segment<3>(3 * c) = U[c] * z.template segment<kK>(NV + kK * c);
  }

 private:
  /// Rows row0 … row0 + rows − 1 of A (any fixed-size matrix with kNz columns) become
  /// [A_v | A_f U] (the other rows of A are left untouched).
  template <class Rows, class Mat>
  void mapRows(const Rows& in, Mat& A, int row0) const {
    const int r = in.rows;
    if (in.uses_v)
      A.block(row0, 0, r, NV) = in.A_v.topRows(r);
    else
      A.block(row0, 0, r, NV).setZero();
    for (int c = 0; c < NC; ++c) {
      if (!in.uses_f)
        A.block(row0, NV + kK * c, r, kK).setZero();
      else if (ForceModel::kDirect)
        A.block(row0, NV + 3 * c, r, 3) = in.A_f.block(0, 3 * c, r, 3);
      else
        A.block(row0, NV + kK * c, r, kK).noalias() = in.A_f.block(0, 3 * c, r, 3) * U[c];
    }
  }
};

}  // namespace keel::wbc
