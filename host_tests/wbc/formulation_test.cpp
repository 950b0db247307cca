// The weighted formulation against a dense reference: H = 2 Σ Aᵀ W A + 2 diag(w), g = −2 Σ Aᵀ W b,
// with the force columns mapped by U (identity or the cone edges), and the constraint rows.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <keel/wbc/formulations/weighted.hpp>
#include <keel/wbc/tasks/posture.hpp>
#include <cstring>
#include <cmath>
#include <limits>
#include <random>

namespace {

constexpr int kNv = 7, kNc = 3, kNf = 3 * kNc;

template <class Model>
void check(std::mt19937& rng) {
  using F = keel::wbc::WeightedFormulation<double, kNv, kNc, Model, 10, 10>;
  constexpr int kNz = F::kNz, kK = Model::kCoords;
  std::uniform_real_distribution<double> u(-1, 1);
  F form;
  Eigen::Matrix<double, kNf, kNz - kNv> U = Eigen::Matrix<double, kNf, kNz - kNv>::Zero();
  for (int c = 0; c < kNc; ++c) {
    const Eigen::Matrix3d R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    form.setConeEdges(c, 0.5 + 0.1 * c, R);
    U.template block<3, kK>(3 * c, kK * c) = form.U[c];
  }
  Eigen::Matrix<double, kNz, kNz> T = Eigen::Matrix<double, kNz, kNz>::Zero();  // z_f = T z
  T.template topLeftCorner<kNv, kNv>().setIdentity();
  T.template bottomRightCorner<kNf, kNz - kNv>() = U;
  (void)T;
  auto P = std::make_unique<typename F::Problem>();
  form.begin(*P);
  Eigen::Matrix<double, kNz, kNz> H = Eigen::Matrix<double, kNz, kNz>::Zero();
  Eigen::Matrix<double, kNz, 1> g = Eigen::Matrix<double, kNz, 1>::Zero();
  for (int task = 0; task < 3; ++task) {
    keel::wbc::TaskRows<double, 4, kNv, kNf> t;
    t.rows = 2 + task % 3;
    t.uses_f = task != 1;
    for (int i = 0; i < t.rows; ++i) {
      for (int k = 0; k < kNv; ++k) t.A_v(i, k) = (k + i) % 3 ? u(rng) : 0.0;  // some exact zeros
      for (int k = 0; k < kNf; ++k) t.A_f(i, k) = t.uses_f ? u(rng) : 0.0;
      t.b[i] = u(rng);
      t.weight[i] = i == 1 ? 0.0 : 1 + u(rng);
    }
    form.addTask(t, *P);
    Eigen::Matrix<double, 4, kNz> A = Eigen::Matrix<double, 4, kNz>::Zero();
    A.template leftCols<kNv>() = t.A_v;
    A.template rightCols<kNz - kNv>() = t.A_f * U;
    for (int i = 0; i < t.rows; ++i) {
      H += 2 * t.weight[i] * A.row(i).transpose() * A.row(i);
      g -= 2 * t.weight[i] * t.b[i] * A.row(i).transpose();
    }
  }
  form.addRegularisation(1e-3, 2e-3, *P);
  for (int i = 0; i < kNz; ++i) H(i, i) += 2 * (i < kNv ? 1e-3 : 2e-3);
  keel::wbc::ConstraintRows<double, 5, kNv, kNf> c;
  c.rows = 5;
  c.uses_f = true;
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < kNv; ++k) c.A_v(i, k) = u(rng);
    for (int k = 0; k < kNf; ++k) c.A_f(i, k) = u(rng);
    c.lower[i] = -1 - i;
    c.upper[i] = 1 + i;
  }
  ASSERT_TRUE(form.addEquality(c, *P));
  ASSERT_TRUE(form.addInequality(c, *P));
  ASSERT_TRUE(form.addInequality(c, *P));
  EXPECT_FALSE(form.addInequality(c, *P)) << "capacity 10 exceeded";
  form.finish(*P);
  EXPECT_LT((P->H - H).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((P->g - g).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(P->n_eq, 5);
  EXPECT_EQ(P->n_in, 10);
  Eigen::Matrix<double, 5, kNz> A;
  A.template leftCols<kNv>() = c.A_v;
  A.template rightCols<kNz - kNv>() = c.A_f * U;
  EXPECT_LT((P->A_eq.template topRows<5>() - A).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((P->C.template middleRows<5>(5) - A).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(P->u[7], 3.0);
  EXPECT_EQ(P->b_eq[4], -5.0);
  for (int i = kNv; i < kNz; ++i) EXPECT_EQ(P->lb[i], Model::kDirect ? -keel::wbc::kInf<double> : 0.0);
}

TEST(WeightedFormulation, MatchesDenseReference) {
  std::mt19937 rng(2);
  for (int k = 0; k < 20; ++k) {
    check<keel::wbc::DirectForce>(rng);
    check<keel::wbc::EdgeCone<4>>(rng);
    check<keel::wbc::EdgeCone<6>>(rng);
  }
}

// The uses_ flags are a contract: a block whose flag is false is never read (common.hpp), which is
// why the friction and CoP writers no longer zero their A_v every tick. NaN in such a block must
// not reach the QP rows, the cost or the right-hand sides.
TEST(WeightedFormulation, BlocksWithTheirFlagOffAreNotRead) {
  using F = keel::wbc::WeightedFormulation<double, kNv, kNc, keel::wbc::DirectForce, 10, 10>;
  constexpr int kNz = F::kNz;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  F form;
  auto P = std::make_unique<typename F::Problem>();
  form.begin(*P);
  keel::wbc::TaskRows<double, 2, kNv, kNf> t;
  t.rows = 2;
  t.uses_v = true;
  t.uses_f = false;
  t.A_v.setConstant(0.5);
  t.A_f.setConstant(nan);
  t.b.setConstant(1.0);
  form.addTask(t, *P);
  keel::wbc::ConstraintRows<double, 3, kNv, kNf> c;
  c.rows = 3;
  c.uses_v = false;
  c.uses_f = true;
  c.A_v.setConstant(nan);
  c.A_f.setConstant(2.0);
  c.lower.setConstant(-1.0);
  c.upper.setConstant(1.0);
  ASSERT_TRUE(form.addEquality(c, *P));
  ASSERT_TRUE(form.addInequality(c, *P));
  form.addRegularisation(1e-3, 1e-3, *P);
  form.finish(*P);
  EXPECT_TRUE(keel::wbc::allFinite(P->H));
  EXPECT_TRUE(keel::wbc::allFinite(P->g));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < kNz; ++j) {
      const double expected = j < kNv ? 0.0 : 2.0;
      EXPECT_EQ(P->A_eq(i, j), expected) << i << "," << j;
      EXPECT_EQ(P->C(i, j), expected) << i << "," << j;
    }
  // the task's force block is off: H's force-force block is the regularisation alone
  EXPECT_EQ(P->H(kNv, kNv), 2e-3);
  EXPECT_EQ(P->H(kNv, 0), 0.0);
}

// TaskRows::selects_v is a hint: the weighted formulation adds a selection row without scanning
// it. The posture task sets it, and its rows must be what the hint says ([0 | I], no forces),
// and must give bitwise the same H and g as the same rows without the hint (the general scan),
// also when the diagonal entries already hold other tasks' terms and some weights are 0.
TEST(WeightedFormulation, SelectionHintGivesBitwiseTheSameCostAsTheScan) {
  using F = keel::wbc::WeightedFormulation<double, kNv, kNc, keel::wbc::DirectForce, 10, 10>;
  using Posture = keel::wbc::PostureTask<double, kNv, kNf>;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  F form;
  Posture posture;
  for (int j = 0; j < Posture::kNj; ++j) {
    posture.weight[j] = j == 2 ? 0.0 : 1 + u(rng);
    posture.kp[j] = 30 + 10 * u(rng);
    posture.q_ref[j] = u(rng);
  }
  Eigen::Matrix<double, Posture::kNj, 1> q, qd;
  for (int j = 0; j < Posture::kNj; ++j) {
    q[j] = u(rng);
    qd[j] = u(rng);
  }
  typename Posture::Rows hinted;
  posture.write(q, qd, hinted);
  ASSERT_EQ(hinted.selects_v, kNv - Posture::kNj);
  ASSERT_FALSE(hinted.uses_f);
  for (int i = 0; i < hinted.rows; ++i)
    for (int k = 0; k < kNv; ++k) ASSERT_EQ(hinted.A_v(i, k), k == hinted.selects_v + i ? 1.0 : 0.0) << i << "," << k;
  typename Posture::Rows scanned = hinted;
  scanned.selects_v = -1;
  keel::wbc::TaskRows<double, 3, kNv, kNf> other;  // a dense task first, so H's diagonal is not 0
  other.rows = 3;
  other.uses_f = true;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < kNv; ++k) other.A_v(i, k) = u(rng);
    for (int k = 0; k < kNf; ++k) other.A_f(i, k) = u(rng);
    other.b[i] = u(rng);
  }
  auto P1 = std::make_unique<typename F::Problem>();
  auto P2 = std::make_unique<typename F::Problem>();
  for (auto* P : {P1.get(), P2.get()}) {
    form.begin(*P);
    form.addTask(other, *P);
  }
  form.addTask(hinted, *P1);
  form.addTask(scanned, *P2);
  for (auto* P : {P1.get(), P2.get()}) {
    form.addRegularisation(1e-3, 2e-3, *P);
    form.finish(*P);
  }
  EXPECT_EQ(std::memcmp(P1->H.data(), P2->H.data(), sizeof(double) * P1->H.size()), 0);
  EXPECT_EQ(std::memcmp(P1->g.data(), P2->g.data(), sizeof(double) * P1->g.size()), 0);
  // and the hinted rows did add their terms: H_kk grew by 2w for each weighted joint
  auto P0 = std::make_unique<typename F::Problem>();
  form.begin(*P0);
  form.addTask(other, *P0);
  form.addRegularisation(1e-3, 2e-3, *P0);
  form.finish(*P0);
  for (int i = 0; i < hinted.rows; ++i) {
    const int k = hinted.selects_v + i;
    EXPECT_NEAR(P1->H(k, k) - P0->H(k, k), 2 * posture.weight[i], 1e-12) << i;
  }
}

TEST(AllFinite, MatchesStdIsfiniteForEverySpecialValue) {
  const double specials[] = {0.0, -0.0, 1.0, -2.5, std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
                             -std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::signaling_NaN()};
  for (double x : specials) {
    Eigen::Matrix<double, 3, 4> m = Eigen::Matrix<double, 3, 4>::Ones();
    EXPECT_TRUE(keel::wbc::allFinite(m));
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) {
        m.setOnes();
        m(i, j) = x;
        EXPECT_EQ(keel::wbc::allFinite(m), std::isfinite(x)) << x << " at " << i << "," << j;
        EXPECT_EQ(keel::wbc::allFinite(m.block(i, j, 1, 1)), std::isfinite(x));  // an expression
        EXPECT_TRUE(keel::wbc::allFinite(m.row((i + 1) % 3)));                   // rows without x
      }
    Eigen::Matrix<float, 5, 1> f = Eigen::Matrix<float, 5, 1>::Zero();
    f[3] = static_cast<float>(x);  // max double overflows to inf in float
    EXPECT_EQ(keel::wbc::allFinite(f), std::isfinite(static_cast<float>(x))) << x;
  }
}

}  // namespace
