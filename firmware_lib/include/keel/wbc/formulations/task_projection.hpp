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
// Storage is fixed (no heap): the used rows of a task are gathered into an r×NV block of capacity
// NV×NV (a task's rank is at most NV, and R ≤ NV is checked at compile time), and the r×r
// eigen-decomposition runs on Eigen's dynamic-size-with-fixed-capacity types, so one instance of
// the decomposition serves every task size (it used to be instantiated per task capacity R: 4 per
// formulation on the G1, ~70 % of a WBIC/WBLC translation unit's compile time under GCC 12).
// Dropped rows (zero weight) no longer enter Λ as zero rows; the kept spectrum is the same.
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
  template <int R, class MatA, class VecB, class Use>
  void addTask(const MatA& A, const VecB& b, int rows, const Use& use) {
    static_assert(R <= NV, "task row capacity above NV: gather storage is NV rows");
    int r = 0;
    for (int i = 0; i < rows && i < R; ++i) r += use[i] ? 1 : 0;
    Jp_.resize(r, NV);
    e_.resize(r);
    S lam0 = S(0);  // max_i A_i M⁻¹ A_iᵀ over the used rows (unprojected scale)
    int k = 0;
    for (int i = 0; i < rows && i < R; ++i) {
      if (!use[i]) continue;
      a_ = A.row(i);
      lam0 = gatherRow(k++, S(b[i]), lam0);
    }
    project(lam0);
  }

 private:
  using RowsV = Eigen::Matrix<S, Eigen::Dynamic, NV, 0, NV, NV>;   // r×NV
  using ColsV = Eigen::Matrix<S, NV, Eigen::Dynamic, 0, NV, NV>;   // NV×r
  using MatR = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, 0, NV, NV>;  // r×r
  using VecR = Eigen::Matrix<S, Eigen::Dynamic, 1, 0, NV, 1>;     // r

  /// Row k of J_pre = a N and e_k = b − a q̈; returns max(lam0, a M⁻¹ aᵀ).
  S gatherRow(int k, S b, S lam0) {
    Jp_.row(k).noalias() = a_ * N;
    e_[k] = b - (a_ * qdd).value();
    const S li = (a_ * Minv * a_.transpose()).value();
    return li > lam0 ? li : lam0;
  }

  /// The projection step on the gathered rows (Jp_, e_), eq. 8–11 of Kim et al. 2019.
  void project(S lam0) {
    const int r = int(Jp_.rows());
    if (r == 0) return;
    MJt_.noalias() = Minv * Jp_.transpose();  // NV×r
    Lam_.noalias() = Jp_ * MJt_;               // r×r
    Lam_ = S(0.5) * (Lam_ + Lam_.transpose()).eval();
    es_.compute(Lam_);
    const auto& lam = es_.eigenvalues();
    inv_.resize(r);
    for (int k = 0; k < r; ++k) {
      const bool keep = lam0 > S(0) && lam[k] > rel_threshold * lam0;
      inv_[k] = keep ? S(1) / lam[k] : S(0);
      rank += keep ? 1 : 0;
    }
    Lpinv_.noalias() = es_.eigenvectors() * inv_.asDiagonal() * es_.eigenvectors().transpose();
    Jbar_.noalias() = MJt_ * Lpinv_;  // NV×r
    qdd.noalias() += Jbar_ * e_;
    P_ = MatV::Identity();
    P_.noalias() -= Jbar_ * Jp_;
    Nn_.noalias() = N * P_;
    N = Nn_;
  }

  Eigen::LLT<MatV> llt_;
  Eigen::Matrix<S, 1, NV> a_;
  RowsV Jp_;
  VecR e_, inv_;
  ColsV MJt_, Jbar_;
  MatR Lam_, Lpinv_;
  MatV P_, Nn_;
  Eigen::SelfAdjointEigenSolver<MatR> es_;
};

}  // namespace keel::wbc
