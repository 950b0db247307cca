// Prioritised task projection with the dynamically consistent pseudo-inverse (Khatib 1987;
// Sentis & Khatib 2005; Kim, Jorgensen, Sentis et al., "Highly dynamic quadruped locomotion via
// whole-body impulse control and model predictive control", arXiv:1909.06586 (2019), eq. 8–11):
//
//   J̄ = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁺                              (dynamically consistent pseudo-inverse)
//   q̈₀ = J̄_c (ẍ_c − J̇_c q̇),     N₀ = I − J̄_c J_c      (contact first)
//   J_i|pre = J_i N_{i−1}
//   q̈_i = q̈_{i−1} + J̄_i|pre (ẍ_i − J̇_i q̇ − J_i q̈_{i−1}),   N_i = N_{i−1}(I − J̄_i|pre J_i|pre)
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
  MatV Minv;   ///< M⁻¹
  MatV N;      ///< null-space projector of the tasks so far
  VecV qdd;    ///< q̈_cmd so far [m/s², rad/s²]
  int rank = 0;  ///< total rank used so far

  /// Start from M (NV×NV, SPD). False if M is not positive definite.
  bool begin(const MatV& M) {
    llt_.compute(M);
    if (llt_.info() != Eigen::Success) return false;
    Minv.setIdentity();
    llt_.solveInPlace(Minv);
    N.setIdentity();
    qdd.setZero();
    rank = 0;
    return true;
  }

  /// Add task rows A (R×NV; only the first `rows` used, rows with use[i] = false dropped) with
  /// targets b: q̈ ← q̈ + J̄_pre (b − A q̈), N ← N (I − J̄_pre J_pre).
  /// False, with q̈, N and rank unchanged, when the eigen-decomposition of J_pre M⁻¹ J_preᵀ
  /// reports no convergence (Eigen's tridiagonal QR gives up after 30·R sweeps; non-finite rows
  /// end there too): the caller must not use the projection for this tick.
  template <int R, class MatA, class VecB, class Use>
  bool addTask(const MatA& A, const VecB& b, int rows, const Use& use) {
    Eigen::Matrix<S, R, NV> Jp;  // J_pre = A N (unused rows zero)
    Eigen::Matrix<S, R, 1> e;
    Jp.setZero();
    e.setZero();
    for (int i = 0; i < rows; ++i) {
      if (!use[i]) continue;
      Jp.row(i).noalias() = A.row(i) * N;
      e[i] = b[i] - (A.row(i) * qdd).value();
    }
    const Eigen::Matrix<S, NV, R> MJt = Minv * Jp.transpose();
    Eigen::Matrix<S, R, R> Lam = Jp * MJt;
    Lam = S(0.5) * (Lam + Lam.transpose()).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<S, R, R>> es(Lam);
    if (es.info() != Eigen::Success) return false;
    const auto& lam = es.eigenvalues();
    S lam0 = S(0);  // max_i A_i M⁻¹ A_iᵀ over the used rows (unprojected scale)
    for (int i = 0; i < rows; ++i) {
      if (!use[i]) continue;
      const S li = (A.row(i) * Minv * A.row(i).transpose()).value();
      lam0 = li > lam0 ? li : lam0;
    }
    Eigen::Matrix<S, R, 1> inv;
    for (int k = 0; k < R; ++k) {
      const bool keep = lam0 > S(0) && lam[k] > rel_threshold * lam0;
      inv[k] = keep ? S(1) / lam[k] : S(0);
      rank += keep ? 1 : 0;
    }
    const Eigen::Matrix<S, R, R> Lpinv = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
    const Eigen::Matrix<S, NV, R> Jbar = MJt * Lpinv;
    qdd.noalias() += Jbar * e;
    // N ← N (I − J̄ J_pre) = N − (N J̄) J_pre: a rank-R update, 2·NV²·R multiply-adds instead of
    // NV³ + NV²·R for forming I − J̄ J_pre and the product (G1: R = 3 … 29 against NV = 35).
    const Eigen::Matrix<S, NV, R> NJbar = N * Jbar;
    N.noalias() -= NJbar * Jp;
    return true;
  }

 private:
  Eigen::LLT<MatV> llt_;
};

}  // namespace keel::wbc
