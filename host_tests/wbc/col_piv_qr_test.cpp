// ColPivQr (wbc/formulations/col_piv_qr.hpp) against its definition and against Eigen's
// ColPivHouseholderQR (dynamic size, test-only): A Π = Q R, QᵀQ = I, R upper triangular with
// non-increasing |R_kk|, the rank Eigen's rank() gives with the same threshold, and Q[:, r:]
// spanning null(Aᵀ) — on random full-rank, rank-deficient, zero-column and duplicate-column
// blocks inside a larger fixed-capacity buffer whose other entries are garbage.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <keel/wbc/formulations/col_piv_qr.hpp>
#include <random>

namespace {

constexpr int kNR = 59, kNC = 59;
using Qr = keel::wbc::ColPivQr<double, kNR, kNC>;
using MatD = Eigen::MatrixXd;

/// Q (rows × rows) from the reflectors: Q = H_0 H_1 … H_{steps−1} applied to I.
MatD formQ(const Qr& qr) {
  const int n = qr.rows();
  MatD Q = MatD::Identity(n, n);
  for (int k = qr.steps() - 1; k >= 0; --k) {
    const double tau = qr.tau(k);
    if (tau == 0) continue;
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
    v[k] = 1;
    for (int i = k + 1; i < n; ++i) v[i] = qr.at(i, k);
    Q -= tau * v * (v.transpose() * Q);
  }
  return Q;
}

/// A random rows × cols matrix of the given rank (product of random factors), entries O(1).
MatD randomOfRank(std::mt19937& rng, int rows, int cols, int rank) {
  std::normal_distribution<double> N(0, 1);
  MatD L(rows, rank), R(rank, cols);
  for (int i = 0; i < L.size(); ++i) L.data()[i] = N(rng);
  for (int i = 0; i < R.size(); ++i) R.data()[i] = N(rng);
  return L * R;
}

struct Checked {
  int rank;
};

/// Factors A (rows × cols) in a buffer filled with garbage elsewhere; checks the factorisation.
Checked factorAndCheck(const MatD& A, double threshold) {
  static Qr qr;  // 28 kB: not on the test's stack
  const int rows = int(A.rows()), cols = int(A.cols());
  qr.input().setConstant(1e30);  // entries outside the block must not be read
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) qr.input()(i, j) = A(i, j);
  qr.factor(rows, cols, threshold);
  EXPECT_EQ(qr.steps(), std::min(rows, cols));

  // permutation is a permutation
  std::vector<int> seen(cols, 0);
  for (int j = 0; j < cols; ++j) {
    EXPECT_GE(qr.perm(j), 0);
    EXPECT_LT(qr.perm(j), cols);
    if (qr.perm(j) >= 0 && qr.perm(j) < cols) ++seen[qr.perm(j)];
  }
  for (int j = 0; j < cols; ++j) EXPECT_EQ(seen[j], 1) << j;

  MatD R = MatD::Zero(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = i; j < cols; ++j) R(i, j) = qr.at(i, j);
  MatD AP(rows, cols);
  for (int j = 0; j < cols; ++j) AP.col(j) = A.col(qr.perm(j));
  const MatD Q = formQ(qr);
  const double scale = 1 + A.cwiseAbs().maxCoeff();
  EXPECT_LE((Q.transpose() * Q - MatD::Identity(rows, rows)).cwiseAbs().maxCoeff(), 1e-14 * rows);
  EXPECT_LE((Q * R - AP).cwiseAbs().maxCoeff(), 1e-14 * rows * scale);
  for (int k = 1; k < qr.steps(); ++k)  // pivoting: non-increasing |R_kk| (to rounding)
    EXPECT_LE(std::fabs(R(k, k)), std::fabs(R(k - 1, k - 1)) * (1 + 1e-12) + 1e-15 * scale) << k;

  // rank as Eigen defines it, with the same threshold
  Eigen::ColPivHouseholderQR<MatD> ref(A);
  ref.setThreshold(threshold);
  EXPECT_EQ(qr.rank(), int(ref.rank()));
  // |R_kk| of Eigen's factorisation (same pivoting rule) for the pivots above the threshold
  for (int k = 0; k < qr.rank(); ++k)
    EXPECT_NEAR(std::fabs(R(k, k)), std::fabs(ref.matrixQR()(k, k)), 1e-10 * scale) << k;
  // Q[:, r:] spans the null space of Aᵀ up to the dropped pivots: Q[:, r:]ᵀ AΠ = R[r:, :], whose
  // entries are at most |R_rr| (each pivot is the largest remaining column norm)
  const int r = qr.rank();
  const double dropped = r < qr.steps() ? std::fabs(R(r, r)) : 0.0;
  if (r < rows)
    EXPECT_LE((A.transpose() * Q.rightCols(rows - r)).cwiseAbs().maxCoeff(), dropped + 1e-12 * rows * scale);
  return {r};
}

TEST(ColPivQr, RandomFullRankShapes) {
  std::mt19937 rng(7);
  const int shapes[][2] = {{59, 6}, {59, 29}, {41, 18}, {12, 12}, {5, 9}, {59, 59}, {1, 3}, {3, 1}};
  for (const auto& sh : shapes) {
    const int rank = std::min(sh[0], sh[1]);
    const auto c = factorAndCheck(randomOfRank(rng, sh[0], sh[1], rank), 1e-9);
    EXPECT_EQ(c.rank, rank) << sh[0] << "x" << sh[1];
  }
}

TEST(ColPivQr, RankDeficient) {
  std::mt19937 rng(11);
  for (int rank : {0, 1, 3, 10, 17}) {
    const auto c = factorAndCheck(randomOfRank(rng, 50, 20, rank), 1e-9);
    EXPECT_EQ(c.rank, rank);
  }
}

TEST(ColPivQr, ZeroAndDuplicateColumns) {
  std::mt19937 rng(3);
  MatD A = randomOfRank(rng, 40, 12, 12);
  A.col(3).setZero();
  A.col(7) = A.col(1);
  A.col(9) = -2.0 * A.col(5);
  A.col(11).setZero();
  const auto c = factorAndCheck(A, 1e-9);
  EXPECT_EQ(c.rank, 8);  // 12 columns, two zero, two copies of others
}

TEST(ColPivQr, GradedColumnsAroundTheThreshold) {
  // Column scales 1 … 1e-12 on orthogonal directions: the rank is the number above 1e-9.
  std::mt19937 rng(5);
  MatD U = randomOfRank(rng, 30, 8, 8);
  Eigen::HouseholderQR<MatD> h(U);
  MatD Qo = h.householderQ() * MatD::Identity(30, 8);
  const double s[8] = {1, 0.5, 1e-3, 1e-6, 3e-8, 1e-10, 1e-11, 1e-12};
  MatD A(30, 8);
  for (int j = 0; j < 8; ++j) A.col(j) = s[j] * Qo.col(j);
  const auto c = factorAndCheck(A, 1e-9);
  EXPECT_EQ(c.rank, 5);
}

TEST(ColPivQr, EmptyBlock) {
  static Qr qr;
  qr.factor(10, 0, 1e-9);
  EXPECT_EQ(qr.steps(), 0);
  EXPECT_EQ(qr.rank(), 0);
}

}  // namespace
