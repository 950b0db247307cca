// Prioritised task projection with the dynamically consistent pseudo-inverse (Khatib 1987;
// Sentis & Khatib 2005; Kim, Jorgensen, Sentis et al., "Highly dynamic quadruped locomotion via
// whole-body impulse control and model predictive control", arXiv:1909.06586 (2019), eq. 8–11):
//
//   J̄ = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁺                              (dynamically consistent pseudo-inverse)
//   q̈₀ = J̄_c (ẍ_c − J̇_c q̇),     N₀ = I − J̄_c J_c      (contact first)
//   J_i|pre = J_i N_{i−1}
//   q̈_i = q̈_{i−1} + J̄_i|pre (ẍ_i − J̇_i q̇ − J_i q̈_{i−1}),   N_i = N_{i−1}(I − J̄_i|pre J_i|pre)
//
// Computed through P_i = N_i M⁻¹ (symmetric) instead of N_i: P_i = P_{i−1} − J̄_i|pre (P_{i−1}J_iᵀ)ᵀ,
// J̄_i|pre = P_{i−1}J_iᵀ Λ_i⁺, Λ_i = J_i P_{i−1} J_iᵀ (addTask()).
//
// A task arrives as rows A q̈ = b (b = ẍ_des − J̇ q̇, the TaskRows / ConstraintRows of common.hpp);
// rows of zero weight are left out. (J M⁻¹ Jᵀ)⁺ is the pseudo-inverse of an R×R symmetric
// positive semidefinite matrix by a fixed-size eigen-decomposition, eigenvalues below
// rel_threshold·λ₀ dropped (rows in the null space of the higher tasks, or dependent rows), with
// λ₀ = max_i A_i M⁻¹ A_iᵀ the scale of the task's rows *before* the projection. (Relative to the
// projected λ_max instead, a task lying entirely in the null space of the higher ones — the swing
// foot's pose task in the tick it is switched on while its contact rows still hold the same foot
// — has only round-off eigenvalues, ~1e-16·λ₀, and they were kept and inverted: q̈ ~ 1e14 on the
// G1 at the single-leg lift-off, WBIC and WBLC failed there.)
// Fixed-size throughout: R is the task's compile-time row capacity (unused rows are zero).
// (One eigensolver type of run-time size in fixed NV×NV storage for every R, instead of one
// fixed-size instantiation per R, was measured on 2026-12-17: instantiate_g1_selectable.cpp
// 108 → 73…92 s with GCC 12, 61 → 50 s with clang 14, the same keel-sim outcomes and metrics,
// but +1.5 % (WBIC) and +4.7 % (WBLC) instructions per stand tick, mostly in the eigensolver's
// QR sweeps on run-time sizes. The tick is what ships, so the fixed sizes were kept.)
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "keel/wbc/common.hpp"

namespace keel::wbc {

template <typename S, int NV>
class DynamicallyConsistentProjection {
 public:
  using MatV = Eigen::Matrix<S, NV, NV>;
  using VecV = Eigen::Matrix<S, NV, 1>;

  S rel_threshold = S(1e-8);  ///< eigenvalues of J_pre M⁻¹ J_preᵀ below this × λ₀ are dropped
  MatV Minv;   ///< M⁻¹ (NV×NV)
  /// P = N M⁻¹ (NV×NV, symmetric positive semidefinite): the inverse inertia projected on the
  /// null space of the tasks so far (N the dynamically consistent null-space projector).
  MatV P;
  VecV qdd;    ///< q̈_cmd so far [m/s², rad/s²]
  int rank = 0;  ///< total rank used so far

  /// Start from M (NV×NV, SPD). False if M is not positive definite.
  bool begin(const MatV& M) {
    llt_.compute(M);
    if (llt_.info() != Eigen::Success) return false;
    // M⁻¹ = L⁻ᵀL⁻¹ from the Cholesky factor M = L Lᵀ, in NV³/3 multiply-adds (a solve against
    // the identity would be NV³, two full triangular solves). Both halves are written as axpy
    // loops over contiguous columns, which the compiler vectorises lane-wise; each entry still
    // accumulates its products in the order of the dot-product form
    //   (L⁻¹)ᵢⱼ = −(Σ_{k=j}^{i−1} Lᵢₖ (L⁻¹)ₖⱼ) / Lᵢᵢ,   (M⁻¹)ᵢⱼ = Σ_{k≥i} (L⁻¹)ₖᵢ (L⁻¹)ₖⱼ  (i ≥ j),
    // k ascending from a zero accumulator, so the result is bitwise that of the dot products.
    // Lit holds L⁻ᵀ (column k = row k of L⁻¹, contiguous for the second half).
    const MatV& L = llt_.matrixLLT();  // its lower triangle holds L
    MatV Lit;
    for (int j = 0; j < NV; ++j) {
      S t[NV];  // t_i = Σ_{k<i} L_ik (L⁻¹)_kj so far, i > k
      for (int i = j; i < NV; ++i) t[i] = S(0);
      for (int k = j; k < NV; ++k) {
        const S x = k == j ? S(1) / L(j, j) : -t[k] / L(k, k);  // (L⁻¹)_kj
        Lit(j, k) = x;
        const S* __restrict Lk = L.data() + k * NV;
        for (int i = k + 1; i < NV; ++i) t[i] += Lk[i] * x;
      }
    }
    for (int j = 0; j < NV; ++j)
      for (int i = j; i < NV; ++i) Minv(i, j) = S(0);
    for (int k = 0; k < NV; ++k) {
      const S* __restrict lk = Lit.data() + k * NV;  // row k of L⁻¹: (L⁻¹)_ki = lk[i], i ≤ k
      for (int j = 0; j <= k; ++j) {
        const S s = lk[j];
        S* __restrict mj = Minv.data() + j * NV;
        for (int i = j; i <= k; ++i) mj[i] += lk[i] * s;
      }
    }
    for (int j = 0; j < NV; ++j)
      for (int i = j + 1; i < NV; ++i) Minv(j, i) = Minv(i, j);
    P = Minv;
    qdd.setZero();
    rank = 0;
    return true;
  }

  /// N = P M (NV×NV, M = L Lᵀ from the factor of begin()): the null-space projector of the tasks
  /// so far (for checks and logs; the projection itself never forms it).
  MatV nullSpaceProjector() const { return P * llt_.reconstructedMatrix(); }

  /// Add task rows A (R×NV; only the first `rows` used, rows with use[i] = false dropped) with
  /// targets b: q̈ ← q̈ + J̄_pre (b − A q̈), P ← P − J̄_pre J_pre M⁻¹.
  /// False, with q̈, P and rank unchanged, when J_pre M⁻¹ J_preᵀ is not finite or its
  /// eigen-decomposition reports no convergence: the caller must not use the projection for
  /// this tick.
  ///
  /// The products go through P instead of N (Khatib's projected inertia; the identity
  /// M⁻¹Nᵀ = N M⁻¹, i.e. P symmetric, holds for every dynamically consistent N):
  ///   M⁻¹J_preᵀ = M⁻¹Nᵀ Aᵀ = P Aᵀ,   Λ = J_pre M⁻¹ J_preᵀ = A P Aᵀ (N idempotent),
  ///   J̄_pre = P Aᵀ Λ⁺,   N J̄_pre = J̄_pre,   so  P' = N' M⁻¹ = P − J̄_pre (P Aᵀ)ᵀ.
  /// J_pre = A N itself is never formed, and A enters only through its non-zeros (a posture row
  /// has one, a contact row 12 of 35 on the G1): per task NV·nnz(A) for P Aᵀ and R·nnz(A) for Λ,
  /// then the R×R eigen-decomposition, and with k kept eigenvalues NV·R·k for J̄'s factors and
  /// NV²·k/2 for the symmetric update of P (its lower triangle, mirrored: P stays exactly
  /// symmetric). Before 2026-12-17 the projection kept N and formed J_pre = A N, M⁻¹J_preᵀ, N J̄
  /// and N (I − J̄ J_pre) densely, 4·NV²·R multiply-adds per task (host_tests/sim/README.md
  /// "WBIC and WBLC").
  template <int R, class MatA, class VecB, class Use>
  bool addTask(const MatA& A, const VecB& b, int rows, const Use& use) {
    Eigen::Matrix<S, NV, R> MJt;  // M⁻¹ J_preᵀ = P Aᵀ (unused rows' columns zero)
    Eigen::Matrix<S, R, 1> e;     // b − A q̈
    int nz[R][NV];                // column indices of row i's non-zeros (a NaN is a non-zero)
    int nnz[R];
    MJt.setZero();
    e.setZero();
    S lam0 = S(0);  // max_i A_i M⁻¹ A_iᵀ over the used rows (unprojected scale)
    for (int i = 0; i < R; ++i) {
      nnz[i] = 0;
      if (i >= rows || !use[i]) continue;
      for (int k = 0; k < NV; ++k)
        if (A(i, k) != S(0)) nz[i][nnz[i]++] = k;
      S ei = b[i], li = S(0);
      for (int t = 0; t < nnz[i]; ++t) {
        const int k = nz[i][t];
        const S a = A(i, k);
        MJt.col(i) += a * P.col(k);
        ei -= a * qdd[k];
        S mk = S(0);
        for (int u = 0; u < nnz[i]; ++u) mk += Minv(k, nz[i][u]) * A(i, nz[i][u]);
        li += a * mk;
      }
      e[i] = ei;
      lam0 = li > lam0 ? li : lam0;
    }
    Eigen::Matrix<S, R, R> Lam;  // A P Aᵀ (every entry assigned below)
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < R; ++j) {
        S l = S(0);
        for (int t = 0; t < nnz[i]; ++t) l += A(i, nz[i][t]) * MJt(nz[i][t], j);
        Lam(i, j) = l;
      }
    Lam = S(0.5) * (Lam + Lam.transpose()).eval();
    if (!Lam.allFinite()) return false;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<S, R, R>> es(Lam);
    if (es.info() != Eigen::Success) return false;
    // Λ⁺ = Σ_t v_t v_tᵀ/λ_t over the kept eigenpairs, so with g_t = M⁻¹J_preᵀ v_t (NV):
    //   J̄_pre e = Σ_t g_t (v_tᵀe)/λ_t,   J̄_pre (M⁻¹J_preᵀ)ᵀ = Σ_t g_t g_tᵀ/λ_t,
    // NV·R·k + NV²·k/2 multiply-adds for k kept of R (the G1 posture task: k ≈ 17 of 29 rows),
    // instead of forming Λ⁺ (R³) and J̄_pre (NV·R²).
    const auto& lam = es.eigenvalues();
    const auto& Vec = es.eigenvectors();
    Eigen::Matrix<S, NV, R> G;  // g_t, t < kept
    S sc[R];                    // 1/λ_t
    S w[R];                     // (v_tᵀe)/λ_t
    int kept = 0;
    for (int c = 0; c < R; ++c) {
      if (!(lam0 > S(0) && lam[c] > rel_threshold * lam0)) continue;
      G.col(kept).noalias() = MJt * Vec.col(c);
      sc[kept] = S(1) / lam[c];
      w[kept] = Vec.col(c).dot(e) * sc[kept];
      ++kept;
    }
    // q̈ and P as axpy loops over G's contiguous columns (vectorised lane-wise by the compiler);
    // every entry accumulates its terms from zero with t ascending, the order of the dot-product
    // form, so the results are bitwise those of the dot products (G itself stays Eigen's product:
    // for small R it sums pairwise, an order a loop would have to copy).
    S acc[NV];
    for (int i = 0; i < NV; ++i) acc[i] = S(0);
    for (int t = 0; t < kept; ++t) {  // q̈ += Σ_t g_t w_t
      const S* __restrict g = G.data() + t * NV;
      for (int i = 0; i < NV; ++i) acc[i] += g[i] * w[t];
    }
    for (int i = 0; i < NV; ++i) qdd[i] += acc[i];
    for (int j = 0; j < NV; ++j) {  // lower triangle of P −= Σ_t g_t g_tᵀ/λ_t, column j
      for (int i = j; i < NV; ++i) acc[i] = S(0);
      for (int t = 0; t < kept; ++t) {
        const S* __restrict g = G.data() + t * NV;
        const S h = g[j] * sc[t];
        for (int i = j; i < NV; ++i) acc[i] += g[i] * h;
      }
      for (int i = j; i < NV; ++i) P(i, j) -= acc[i];
    }
    for (int j = 1; j < NV; ++j)
      for (int i = 0; i < j; ++i) P(i, j) = P(j, i);
    rank += kept;
    return true;
  }

 private:
  Eigen::LLT<MatV> llt_;
};

}  // namespace keel::wbc
