// Householder QR with column pivoting of the leading rows × cols block of a fixed-capacity
// matrix: A Π = Q R (Golub & Van Loan, Matrix Computations, 4th ed., Alg. 5.4.1), the column
// norms downdated after each step and recomputed when the downdate cancels (the safeguard of
// LAPACK xGEQP3; Drmač & Bujanović, SIAM J. Matrix Anal. Appl. 29(3), 2008).
//
// Why not Eigen::ColPivHouseholderQR: it factors the whole fixed-size matrix. The hierarchical
// QP (hierarchical_qp.hpp) factors Āᵀ, nz × m with m the rows of one level (G1: 6–29) in a
// buffer sized for the largest level (59 × 59); Eigen's fixed-size QR then runs min(59, 59)
// Householder steps with pivot searches and norm updates over all 59 columns, most of them zero
// padding (a quarter of the HQP's tick). Here only the block in use is touched: O(rows·cols²).
//
// Conventions (those of Eigen's class, so the caller's algebra is unchanged): after factor(),
// at(i, j) for i ≤ j < cols is R, for i > j the essential part of Householder vector j
// (v_j = [1; at(j+1:rows, j)], H_j = I − τ_j v_j v_jᵀ, Q = H_0 H_1 … H_{steps−1}); tau(k) = τ_k
// (0 for k ≥ steps(): an identity); perm(j) = the column of A at position j of AΠ.
// rank(): the number of |R_kk| > threshold · max_k |R_kk| among the pivots taken before every
// remaining column norm fell to rounding level (Eigen's definition of rank()).
// No heap, no recursion; every loop is bounded by rows ≤ NR, cols ≤ NC.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace keel::wbc {

template <typename S, int NR, int NC>
class ColPivQr {
 public:
  using Mat = Eigen::Matrix<S, NR, NC>;

  /// The matrix to factor: fill entries (i, j), i < rows, j < cols, then call factor(rows, cols).
  Mat& input() { return qr_; }

  /// Factor the leading rows × cols block of input() in place (1 ≤ rows ≤ NR, 0 ≤ cols ≤ NC;
  /// sizes outside are clamped). threshold: relative pivot threshold of rank() (≥ 0).
  void factor(int rows, int cols, S threshold) {
    rows_ = rows < 0 ? 0 : (rows > NR ? NR : rows);
    cols_ = cols < 0 ? 0 : (cols > NC ? NC : cols);
    steps_ = rows_ < cols_ ? rows_ : cols_;
    for (int j = 0; j < NC; ++j) {
      perm_[j] = j;
      tau_[j] = S(0);
    }
    S max_norm = S(0);
    for (int j = 0; j < cols_; ++j) {
      norm_upd_[j] = norm_dir_[j] = columnNorm(j, 0);
      max_norm = norm_upd_[j] > max_norm ? norm_upd_[j] : max_norm;
    }
    const S eps = std::numeric_limits<S>::epsilon();
    const S tiny = max_norm * eps;
    const S threshold_helper = rows_ > 0 ? tiny * tiny / S(rows_) : S(0);
    const S downdate_threshold = std::sqrt(eps);
    nonzero_pivots_ = steps_;
    max_pivot_ = S(0);
    for (int k = 0; k < steps_; ++k) {
      int p = k;  // first column of largest (downdated) norm
      for (int j = k + 1; j < cols_; ++j)
        if (norm_upd_[j] > norm_upd_[p]) p = j;
      if (nonzero_pivots_ == steps_ && norm_upd_[p] * norm_upd_[p] < threshold_helper * S(rows_ - k))
        nonzero_pivots_ = k;
      if (p != k) {
        for (int i = 0; i < rows_; ++i) {
          const S t = qr_(i, k);
          qr_(i, k) = qr_(i, p);
          qr_(i, p) = t;
        }
        swap(perm_[k], perm_[p]);
        swap(norm_upd_[k], norm_upd_[p]);
        swap(norm_dir_[k], norm_dir_[p]);
      }
      // Householder vector of column k below the diagonal: H x = β e_1.
      const S alpha = qr_(k, k);
      S sigma = S(0);
      for (int i = k + 1; i < rows_; ++i) sigma += qr_(i, k) * qr_(i, k);
      S beta;
      if (sigma <= std::numeric_limits<S>::min()) {
        beta = alpha;  // already a multiple of e_1: H = I
        tau_[k] = S(0);
        for (int i = k + 1; i < rows_; ++i) qr_(i, k) = S(0);
      } else {
        const S mu = std::sqrt(alpha * alpha + sigma);
        beta = alpha >= S(0) ? -mu : mu;
        const S inv = S(1) / (alpha - beta);
        for (int i = k + 1; i < rows_; ++i) qr_(i, k) *= inv;
        tau_[k] = (beta - alpha) / beta;
      }
      qr_(k, k) = beta;
      const S ab = std::fabs(beta);
      max_pivot_ = ab > max_pivot_ ? ab : max_pivot_;
      // Apply H_k to the remaining columns and downdate their norms.
      const S tk = tau_[k];
      for (int j = k + 1; j < cols_; ++j) {
        if (tk != S(0)) {
          S s = qr_(k, j);
          for (int i = k + 1; i < rows_; ++i) s += qr_(i, k) * qr_(i, j);
          s *= tk;
          qr_(k, j) -= s;
          for (int i = k + 1; i < rows_; ++i) qr_(i, j) -= s * qr_(i, k);
        }
        if (norm_upd_[j] != S(0)) {
          const S ratio = std::fabs(qr_(k, j)) / norm_upd_[j];
          S t = (S(1) + ratio) * (S(1) - ratio);
          t = t < S(0) ? S(0) : t;
          const S rel = norm_upd_[j] / norm_dir_[j];
          if (t * rel * rel <= downdate_threshold) {
            norm_dir_[j] = columnNorm(j, k + 1);
            norm_upd_[j] = norm_dir_[j];
          } else {
            norm_upd_[j] *= std::sqrt(t);
          }
        }
      }
    }
    threshold_ = threshold;
  }

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int steps() const { return steps_; }
  S at(int i, int j) const { return qr_(i, j); }
  S tau(int k) const { return tau_[k]; }
  int perm(int j) const { return perm_[j]; }
  S maxPivot() const { return max_pivot_; }
  int rank() const {
    const S thr = threshold_ * max_pivot_;
    int r = 0;
    for (int k = 0; k < nonzero_pivots_; ++k) r += std::fabs(qr_(k, k)) > thr ? 1 : 0;
    return r;
  }

 private:
  S columnNorm(int j, int from) const {
    S s = S(0);
    for (int i = from; i < rows_; ++i) s += qr_(i, j) * qr_(i, j);
    return std::sqrt(s);
  }
  template <typename T>
  static void swap(T& a, T& b) {
    const T t = a;
    a = b;
    b = t;
  }

  Mat qr_;
  S tau_[NC > 0 ? NC : 1] = {};
  S norm_upd_[NC > 0 ? NC : 1] = {};
  S norm_dir_[NC > 0 ? NC : 1] = {};
  int perm_[NC > 0 ? NC : 1] = {};
  int rows_ = 0, cols_ = 0, steps_ = 0, nonzero_pivots_ = 0;
  S max_pivot_ = S(0), threshold_ = S(0);
};

}  // namespace keel::wbc
