// DynamicallyConsistentProjection (wbc/formulations/task_projection.hpp, the WBIC/WBLC task stack)
// against its definition, computed independently here with dynamic-size Eigen and explicit
// inverses: J̄ = M⁻¹Aᵀ(A M⁻¹ Aᵀ)⁻¹ for full-rank rows, N = I − J̄A, the priorities (a lower task
// never changes a higher one's result), the pseudo-inverse on dependent rows (least squares, not
// a basic solution: duplicated rows with targets 1 and 3 give 2), and the failure contract: M not
// positive definite → begin() false; a non-finite row → addTask() false with q̈, P = N M⁻¹, rank
// unchanged; and P = N M⁻¹ symmetric (the identity the projection's products rest on).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <keel/wbc/formulations/task_stack.hpp>  // DynamicallyConsistentProjection, RowUse
#include <cstring>
#include <limits>
#include <random>

namespace {

constexpr int kNv = 7;
using Proj = keel::wbc::DynamicallyConsistentProjection<double, kNv>;
using MatV = Eigen::Matrix<double, kNv, kNv>;
using VecV = Eigen::Matrix<double, kNv, 1>;
using MatD = Eigen::MatrixXd;

using keel::wbc::RowUse;
template <int R>
RowUse<R> all(int rows) {
  RowUse<R> s;
  for (int i = 0; i < R; ++i) s.use[i] = i < rows;
  return s;
}

MatV randomSpd(std::mt19937& rng) {
  std::normal_distribution<double> N(0, 1);
  MatV B;
  for (int i = 0; i < B.size(); ++i) B.data()[i] = N(rng);
  return B * B.transpose() + 0.5 * MatV::Identity();
}

template <int R>
Eigen::Matrix<double, R, kNv> randomRows(std::mt19937& rng) {
  std::normal_distribution<double> N(0, 1);
  Eigen::Matrix<double, R, kNv> A;
  for (int i = 0; i < A.size(); ++i) A.data()[i] = N(rng);
  return A;
}

/// The reference projector for full-rank rows A (r × NV): I − M⁻¹Aᵀ(A M⁻¹ Aᵀ)⁻¹A.
MatD referenceN(const MatD& M, const MatD& A) {
  const MatD Mi = M.inverse();
  return MatD::Identity(M.rows(), M.cols()) - Mi * A.transpose() * (A * Mi * A.transpose()).inverse() * A;
}

TEST(TaskProjection, MatchesTheDefinitionAndKeepsPriorities) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const MatV M = randomSpd(rng);
    const auto A1 = randomRows<2>(rng);
    const auto A2 = randomRows<3>(rng);
    const Eigen::Vector2d b1(0.3, -1.2);
    const Eigen::Vector3d b2(2.0, 0.5, -0.7);
    Proj p;
    ASSERT_TRUE(p.begin(M));
    ASSERT_TRUE(p.addTask<2>(A1, b1, 2, all<2>(2)));
    // task 1 alone: q̈ = J̄₁ b₁ (the M-weighted least-norm solution), N = N₁
    const MatD Mi = MatD(M).inverse();
    const MatD Jbar1 = Mi * MatD(A1).transpose() * (MatD(A1) * Mi * MatD(A1).transpose()).inverse();
    EXPECT_LT((VecV(p.qdd) - Jbar1 * b1).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((MatD(p.nullSpaceProjector()) - referenceN(M, A1)).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((MatD(p.P) - referenceN(M, A1) * Mi).cwiseAbs().maxCoeff(), 1e-10);  // P = N M⁻¹
    EXPECT_TRUE(p.P == p.P.transpose());
    EXPECT_EQ(p.rank, 2);
    ASSERT_TRUE(p.addTask<3>(A2, b2, 3, all<3>(3)));
    // 2 + 3 ≤ 7 generic rows: both tasks are met, and N is the projector of the stacked rows
    EXPECT_LT((A1 * p.qdd - b1).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((A2 * p.qdd - b2).cwiseAbs().maxCoeff(), 1e-10);
    MatD A12(5, kNv);
    A12 << MatD(A1), MatD(A2);
    EXPECT_LT((MatD(p.nullSpaceProjector()) - referenceN(M, A12)).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((MatD(p.P) - referenceN(M, A12) * Mi).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_TRUE(p.P == p.P.transpose());
    EXPECT_EQ(p.rank, 5);
    // a third task that contradicts the first (the same rows, other targets) lies entirely in the
    // span of the higher tasks: nothing changes, no rank is added
    const VecV qdd_before = p.qdd;
    const Eigen::Vector2d b3(5.0, 5.0);
    ASSERT_TRUE(p.addTask<2>(A1, b3, 2, all<2>(2)));
    EXPECT_LT((p.qdd - qdd_before).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(p.rank, 5);
  }
}

TEST(TaskProjection, DependentRowsGetTheLeastSquaresCompromise) {
  // rows a and a (duplicated) with targets 1 and 3: the pseudo-inverse gives a q̈ = 2 (the least-
  // squares compromise; a basic solution would pick 1 or 3), rank 1, and the unused third row
  // (use = false) is ignored whatever it holds.
  std::mt19937 rng(11);
  const MatV M = randomSpd(rng);
  Eigen::Matrix<double, 3, kNv> A = Eigen::Matrix<double, 3, kNv>::Zero();
  A.row(0) = randomRows<1>(rng);
  A.row(1) = A.row(0);
  A.row(2).setConstant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Vector3d b(1.0, 3.0, 100.0);
  RowUse<3> use = all<3>(2);  // rows 0 and 1
  Proj p;
  ASSERT_TRUE(p.begin(M));
  ASSERT_TRUE(p.addTask<3>(A, b, 3, use));
  EXPECT_NEAR((A.row(0) * p.qdd).value(), 2.0, 1e-10);
  EXPECT_EQ(p.rank, 1);
  // and the result is the M-weighted least-norm one: q̈ = J̄ (a q̈ = 2) for the single row a
  const MatD a = A.row(0);
  const MatD Mi = MatD(M).inverse();
  const MatD qref = Mi * a.transpose() * (2.0 / (a * Mi * a.transpose())(0, 0));
  EXPECT_LT((MatD(p.qdd) - qref).cwiseAbs().maxCoeff(), 1e-10);
}

// begin()'s M⁻¹ is written as vectorisable axpy loops whose every entry sums in the order of the
// dot-product form (task_projection.hpp); that order is the determinism contract across targets.
// Reference: the dot products themselves, from the same factor L (Eigen's LLT of M).
TEST(TaskProjection, InverseInertiaIsBitwiseTheDotProductForm) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 200; ++trial) {
    VecV d;  // spread the scales: M = D M₀ D stays SPD
    for (int i = 0; i < kNv; ++i) d[i] = std::pow(10.0, i % 4 - 2);
    const MatV M = d.asDiagonal() * randomSpd(rng) * d.asDiagonal();
    Proj proj;
    ASSERT_TRUE(proj.begin(M));
    const Eigen::LLT<MatV> llt(M);
    const MatV& L = llt.matrixLLT();
    MatV Li = MatV::Zero();
    for (int j = 0; j < kNv; ++j) {
      Li(j, j) = 1.0 / L(j, j);
      for (int i = j + 1; i < kNv; ++i) {
        double acc = 0.0;
        for (int k = j; k < i; ++k) acc += L(i, k) * Li(k, j);
        Li(i, j) = -acc / L(i, i);
      }
    }
    for (int j = 0; j < kNv; ++j)
      for (int i = j; i < kNv; ++i) {
        double acc = 0.0;
        for (int k = i; k < kNv; ++k) acc += Li(k, i) * Li(k, j);
        ASSERT_EQ(std::memcmp(&acc, &proj.Minv(i, j), sizeof acc), 0) << trial << ": (" << i << ", " << j << ")";
        ASSERT_EQ(std::memcmp(&acc, &proj.Minv(j, i), sizeof acc), 0) << trial << ": (" << j << ", " << i << ")";
      }
    ASSERT_EQ(std::memcmp(proj.P.data(), proj.Minv.data(), sizeof(MatV)), 0);
  }
}

TEST(TaskProjection, RefusesANonPositiveDefiniteMassMatrix) {
  std::mt19937 rng(3);
  MatV M = randomSpd(rng);
  M(2, 2) = -1.0;
  Proj p;
  EXPECT_FALSE(p.begin(M));
}

TEST(TaskProjection, ANonFiniteRowFailsAndLeavesTheProjectionUnchanged) {
  std::mt19937 rng(5);
  const MatV M = randomSpd(rng);
  const auto A1 = randomRows<2>(rng);
  const Eigen::Vector2d b1(0.3, -1.2);
  for (const double bad : {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    Proj p;
    ASSERT_TRUE(p.begin(M));
    ASSERT_TRUE(p.addTask<2>(A1, b1, 2, all<2>(2)));
    const VecV qdd = p.qdd;
    const MatV P = p.P;
    auto A2 = randomRows<2>(rng);
    A2(1, 3) = bad;
    EXPECT_FALSE(p.addTask<2>(A2, b1, 2, all<2>(2))) << bad;
    EXPECT_EQ(p.rank, 2);
    EXPECT_TRUE(p.qdd == qdd);  // bitwise: not touched
    EXPECT_TRUE(p.P == P);
  }
}

}  // namespace
