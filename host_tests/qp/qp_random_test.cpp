// Randomised property tests: optimality is certified by the long-double KKT check
// (kkt_check.hpp), infeasibility by the returned Farkas certificate. Fixed seeds.
//   random SPD H with condition numbers up to 1e8 (dense, or with a trailing diagonal block),
//   random rows around a known feasible point (one- and two-sided, l = u, bounds),
//   degenerate cases: duplicated rows, dependent equalities, zero rows, all or no constraints
//   active, and infeasible sets.
// Every test runs twice, once per cold search (Settings::cold_form, solver.hpp (10)): test names
// end in /RangeSpace and /Orthogonal.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <random>

#include "fixture_io.hpp"
#include "keel/qp/solver.hpp"
#include "kkt_check.hpp"

namespace keel::qp::test {
namespace {

constexpr int kN = 10, kNE = 4, kNI = 18;
using Sol = Solver<double, kN, kNE, kNI>;
using Prob = Problem<double, kN, kNE, kNI>;
using Res = Result<double, kN, kNE, kNI>;
const double kInf = std::numeric_limits<double>::infinity();

// The cold form of the running test (set by the fixture), and the settings every test starts from.
ColdForm g_form = ColdForm::kRangeSpace;
Settings base() {
  Settings s;
  s.cold_form = g_form;
  return s;
}

class QpRandom : public ::testing::TestWithParam<ColdForm> {
 protected:
  void SetUp() override { g_form = GetParam(); }
};

struct Gen {
  std::mt19937_64 rng;
  explicit Gen(unsigned seed) : rng(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  double nrm() { return std::normal_distribution<double>(0, 1)(rng); }
  bool coin(double p) { return uni(0, 1) < p; }
};

// H = Q diag(λ) Qᵀ with log-uniform λ in [1, cond] (both ends present). With nd < n, H is
// blkdiag(dense nd×nd, diagonal) — the WBC structure.
std::vector<double> randomSpd(Gen& g, int n, int nd, double cond) {
  std::vector<double> H(n * n, 0.0);
  Eigen::MatrixXd A(nd, nd);
  for (int i = 0; i < nd; ++i)
    for (int j = 0; j < nd; ++j) A(i, j) = g.nrm();
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
  Eigen::VectorXd lam(nd);
  for (int i = 0; i < nd; ++i) lam[i] = std::pow(cond, i == 0 ? 0.0 : (i == 1 ? 1.0 : g.uni(0, 1)));
  const Eigen::MatrixXd Hd = Q * lam.asDiagonal() * Q.transpose();
  for (int i = 0; i < nd; ++i)
    for (int j = 0; j < nd; ++j) H[i * n + j] = 0.5 * (Hd(i, j) + Hd(j, i));
  for (int i = nd; i < n; ++i) H[i * n + i] = std::pow(cond, g.uni(0, 1));
  return H;
}

struct Spec {
  int n_eq = 2, n_in = 12;
  double cond = 1e4;
  int nd = kN;
  double p_sparse = 0.3, p_twosided = 0.4, p_eqrow = 0.1, p_bound = 0.3;
};

// Random instance with a feasible point z_f; the unconstrained minimum is pushed away from it
// so that several constraints are active.
DenseQp randomQp(Gen& g, const Spec& s, std::vector<double>* zf_out = nullptr) {
  DenseQp q;
  q.n = kN;
  q.n_eq = s.n_eq;
  q.n_in = s.n_in;
  q.H = randomSpd(g, kN, s.nd, s.cond);
  std::vector<double> zf(kN), zt(kN);
  for (int j = 0; j < kN; ++j) {
    zf[j] = g.nrm();
    zt[j] = zf[j] + 3 * g.nrm();
  }
  q.g.assign(kN, 0);
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) q.g[i] -= q.H[i * kN + j] * zt[j];
  auto randRow = [&](std::vector<double>& M, int i) {
    for (int j = 0; j < kN; ++j) M[i * kN + j] = g.coin(s.p_sparse) ? 0.0 : g.nrm();
  };
  q.A_eq.assign(s.n_eq * kN, 0);
  q.b_eq.assign(s.n_eq, 0);
  for (int i = 0; i < s.n_eq; ++i) {
    randRow(q.A_eq, i);
    for (int j = 0; j < kN; ++j) q.b_eq[i] += q.A_eq[i * kN + j] * zf[j];
  }
  q.C.assign(s.n_in * kN, 0);
  q.l.assign(s.n_in, -kInf);
  q.u.assign(s.n_in, kInf);
  for (int i = 0; i < s.n_in; ++i) {
    randRow(q.C, i);
    double cz = 0;
    for (int j = 0; j < kN; ++j) cz += q.C[i * kN + j] * zf[j];
    if (g.coin(s.p_eqrow)) {
      q.l[i] = q.u[i] = cz;
    } else if (g.coin(s.p_twosided)) {
      q.l[i] = cz - g.uni(0, 1);
      q.u[i] = cz + g.uni(0, 1);
    } else if (g.coin(0.5)) {
      q.u[i] = cz + g.uni(0, 0.5);
    } else {
      q.l[i] = cz - g.uni(0, 0.5);
    }
  }
  q.lb.assign(kN, -kInf);
  q.ub.assign(kN, kInf);
  for (int j = 0; j < kN; ++j) {
    if (g.coin(s.p_bound)) q.lb[j] = zf[j] - g.uni(0, 1);
    if (g.coin(s.p_bound)) q.ub[j] = zf[j] + g.uni(0, 1);
  }
  if (zf_out) *zf_out = zf;
  return q;
}

struct Checked {
  Status status;
  KktResiduals kkt;
  Certificate cert;
  std::vector<double> z, y_in;
};

Checked solveAndCheck(const DenseQp& q, Sol& solver, const Settings& st = base()) {
  auto p = std::make_unique<Prob>();
  auto r = std::make_unique<Res>();
  EXPECT_TRUE(toProblem(q, *p));
  Checked c;
  c.status = solver.solve(*p, st, *r);
  c.z.assign(r->z.data(), r->z.data() + q.n);
  c.y_in.assign(r->y_in.data(), r->y_in.data() + q.n_in);
  const std::vector<double> ye(r->y_eq.data(), r->y_eq.data() + q.n_eq), yb(r->y_bnd.data(), r->y_bnd.data() + q.n);
  if (c.status == Status::kInfeasible) c.cert = checkCertificate(q, ye, c.y_in, yb);
  else c.kkt = kktResiduals(q, c.z, ye, c.y_in, yb);
  return c;
}

void expectOptimal(const Checked& c) {
  ASSERT_EQ(c.status, Status::kOptimal) << toString(c.status);
  EXPECT_LE(double(c.kkt.stat), 1e-8);
  EXPECT_LE(double(c.kkt.prim), 1e-8);
  EXPECT_LE(double(c.kkt.dual), 1e-8);
  EXPECT_LE(double(c.kkt.comp), 1e-8);
}

void expectInfeasible(const Checked& c) {
  ASSERT_EQ(c.status, Status::kInfeasible) << toString(c.status);
  EXPECT_NEAR(double(c.cert.sigma), -1.0, 1e-9);
  EXPECT_TRUE(c.cert.proves(1e8)) << "residual " << double(c.cert.residual) << " wrong side "
                                  << double(c.cert.wrong_side);
}

TEST_P(QpRandom, ConditionNumbersUpTo1e8) {
  auto solver = std::make_unique<Sol>();
  int trial = 0;
  for (double cond : {1.0, 1e2, 1e4, 1e6, 1e8})
    for (int nd : {kN, 6, 0})
      for (int rep = 0; rep < 60; ++rep, ++trial) {
        SCOPED_TRACE("cond " + std::to_string(cond) + " nd " + std::to_string(nd) + " rep " + std::to_string(rep));
        Gen g(1000 + trial);
        Spec s;
        s.cond = cond;
        s.nd = nd;
        s.n_eq = rep % 4;
        s.n_in = 4 + rep % 15;
        expectOptimal(solveAndCheck(randomQp(g, s), *solver));
      }
}

TEST_P(QpRandom, WarmStartFromUnrelatedProblems) {
  // A warm start from any previous working set (here: the previous random problem) is safe.
  auto solver = std::make_unique<Sol>();
  Settings st = base();
  st.warm_start = true;
  for (int rep = 0; rep < 200; ++rep) {
    SCOPED_TRACE(rep);
    Gen g(5000 + rep);
    Spec s;
    s.n_eq = 2;
    s.n_in = 14;
    expectOptimal(solveAndCheck(randomQp(g, s), *solver, st));
  }
}

TEST_P(QpRandom, DuplicatedRows) {
  auto solver = std::make_unique<Sol>();
  for (int rep = 0; rep < 100; ++rep) {
    SCOPED_TRACE(rep);
    Gen g(7000 + rep);
    Spec s;
    s.n_in = 8;
    DenseQp q = randomQp(g, s);
    // append copies of rows 0..5: exact, scaled by 2, and mirrored (−a, −u, −l)
    for (int k = 0; k < 6; ++k) {
      const double f = k % 3 == 0 ? 1.0 : (k % 3 == 1 ? 2.0 : -1.0);
      for (int j = 0; j < kN; ++j) q.C.push_back(f * q.C[k * kN + j]);
      q.l.push_back(f > 0 ? f * q.l[k] : f * q.u[k]);
      q.u.push_back(f > 0 ? f * q.u[k] : f * q.l[k]);
    }
    q.n_in += 6;
    expectOptimal(solveAndCheck(q, *solver));
  }
}

TEST_P(QpRandom, NearDuplicateRowsOnASignKnownColumn) {
  // `hard`-like twins (../shared/qp/FORMAT.md: row k again with one coefficient times 1 + ε),
  // on a column with a sign source (the bound z_j ≥ 0, or the one-entry row z_j ≥ 0): the
  // presolve (solver.hpp (9)) sets one of a pair aside when the other implies it. With it on and
  // off: with it, every instance is solved (KKT checked in long double on the full rows) or
  // certified infeasible as without it; where both are optimal the optima (unique: H is SPD)
  // agree. Without it the solver returns kNumericalFailure on 7 of these 200 (measured
  // 2026-12-17): the twins' exchange near the optimum (solver.hpp, the cycling guard) leaves an
  // incremental iterate that does not verify; that is a truthful status, printed, not asserted.
  auto on = std::make_unique<Sol>();
  auto off = std::make_unique<Sol>();
  Settings st_on = base(), st_off = base();
  st_on.warm_start = st_off.warm_start = false;
  st_off.set_aside_implied_rows = false;
  int set_aside = 0, optimal = 0, off_failed = 0;
  for (int rep = 0; rep < 200; ++rep) {
    SCOPED_TRACE(rep);
    Gen g(17000 + rep);
    Spec s;
    s.n_in = 9;
    s.p_sparse = 0.5;
    std::vector<double> zf;
    DenseQp q = randomQp(g, s, &zf);
    int j = 0;
    for (int k = 1; k < kN; ++k) j = std::fabs(zf[k]) > std::fabs(zf[j]) ? k : j;
    const double sgn = zf[j] > 0 ? 1.0 : -1.0;  // the sign of z_j at the feasible point
    if (rep % 2 == 0) {
      q.lb[j] = sgn > 0 ? 0.0 : -kInf;
      q.ub[j] = sgn > 0 ? kInf : 0.0;
    } else {  // the one-entry row sgn·z_j ≥ 0 (row 0), written as −sgn·z_j ≤ 0 on odd reps of 4
      for (int c = 0; c < kN; ++c) q.C[c] = c == j ? (rep % 4 == 1 ? sgn : -sgn) : 0.0;
      q.l[0] = rep % 4 == 1 ? 0.0 : -kInf;
      q.u[0] = rep % 4 == 1 ? kInf : 0.0;
    }
    for (int k = 1; k < 8 && q.n_in < kNI; ++k) {
      // one-sided rows, as `hard`'s pyramid sides: a twin of a two-sided or l = u row would pin
      // δ·z_j to an interval of width ~0 (near-dependent rows, a different test)
      if (q.C[k * kN + j] == 0.0 || (q.l[k] > -kInf) == (q.u[k] < kInf)) continue;
      const double eps = (g.coin(0.5) ? 1 : -1) * std::pow(10.0, g.uni(-9, -3));
      for (int c = 0; c < kN; ++c) q.C.push_back(q.C[k * kN + c] * (c == j ? 1 + eps : 1.0));
      q.l.push_back(q.l[k]);
      q.u.push_back(q.u[k]);
      ++q.n_in;
    }
    const Checked a = solveAndCheck(q, *on, st_on);
    set_aside += on->impliedRows();
    const Checked b = solveAndCheck(q, *off, st_off);
    EXPECT_EQ(off->impliedRows(), 0);
    if (b.status == Status::kInfeasible) {
      expectInfeasible(a);
      continue;
    }
    expectOptimal(a);
    ++optimal;
    if (b.status != Status::kOptimal) {
      ++off_failed;
      std::printf("rep %d: presolve off: %s\n", rep, toString(b.status));
      continue;
    }
    expectOptimal(b);
    for (int c = 0; c < kN; ++c) EXPECT_NEAR(a.z[c], b.z[c], 1e-7 * (1 + std::fabs(b.z[c])));
  }
  std::printf("optimal %d, set aside %d rows, presolve off not optimal on %d\n", optimal, set_aside, off_failed);
  EXPECT_GE(optimal, 150);
  EXPECT_GE(set_aside, 100);  // the presolve is exercised, not bypassed
}

TEST_P(QpRandom, DependentEqualities) {
  auto solver = std::make_unique<Sol>();
  for (int rep = 0; rep < 100; ++rep) {
    SCOPED_TRACE(rep);
    Gen g(8000 + rep);
    Spec s;
    s.n_eq = 2;
    DenseQp q = randomQp(g, s);
    // row 2 = row 0 + 0.5·row 1 (consistent), row 3 = row 1 (duplicate)
    for (int j = 0; j < kN; ++j) q.A_eq.push_back(q.A_eq[j] + 0.5 * q.A_eq[kN + j]);
    q.b_eq.push_back(q.b_eq[0] + 0.5 * q.b_eq[1]);
    for (int j = 0; j < kN; ++j) q.A_eq.push_back(q.A_eq[kN + j]);
    q.b_eq.push_back(q.b_eq[1]);
    q.n_eq = 4;
    expectOptimal(solveAndCheck(q, *solver));
  }
}

TEST_P(QpRandom, ZeroRows) {
  auto solver = std::make_unique<Sol>();
  for (int rep = 0; rep < 50; ++rep) {
    SCOPED_TRACE(rep);
    Gen g(9000 + rep);
    Spec s;
    s.n_eq = 1;
    s.n_in = 10;
    DenseQp q = randomQp(g, s);
    for (int j = 0; j < kN; ++j) q.C[3 * kN + j] = 0.0;  // 0 within [l, u]
    q.l[3] = -1;
    q.u[3] = 0;
    for (int j = 0; j < kN; ++j) q.C[5 * kN + j] = 0.0;  // l = u = 0
    q.l[5] = q.u[5] = 0;
    q.A_eq.resize(2 * kN, 0.0);  // zero equality row with b = 0
    q.b_eq.push_back(0);
    q.n_eq = 2;
    expectOptimal(solveAndCheck(q, *solver));
  }
}

TEST_P(QpRandom, AllConstraintsActive) {
  // n_eq + n_in = n rows with l = u: a unique feasible point, every row active.
  auto solver = std::make_unique<Sol>();
  for (int rep = 0; rep < 100; ++rep) {
    SCOPED_TRACE(rep);
    Gen g(10000 + rep);
    Spec s;
    s.n_eq = 3;
    s.n_in = kN - 3;
    s.p_eqrow = 1.0;
    s.p_sparse = 0.0;
    s.p_bound = 0.0;
    std::vector<double> zf;
    DenseQp q = randomQp(g, s, &zf);
    const Checked c = solveAndCheck(q, *solver);
    expectOptimal(c);
    double e = 0;
    for (int j = 0; j < kN; ++j) e = std::max(e, std::fabs(c.z[j] - zf[j]));
    EXPECT_LE(e, 1e-8 * 1e4);  // rows are random normals: cond(A) up to ~1e4 in 100 draws
  }
}

TEST_P(QpRandom, AllInequalitiesActiveAtVertex) {
  // One-sided rows through z_f, with the unconstrained minimum beyond every one of them.
  auto solver = std::make_unique<Sol>();
  for (int rep = 0; rep < 100; ++rep) {
    SCOPED_TRACE(rep);
    Gen g(11000 + rep);
    DenseQp q;
    q.n = kN;
    q.n_eq = 0;
    q.n_in = kN;
    q.H = randomSpd(g, kN, kN, 1e3);
    std::vector<double> zf(kN);
    for (double& x : zf) x = g.nrm();
    q.C.assign(kN * kN, 0);
    for (int i = 0; i < kN; ++i) q.C[i * kN + i] = 1.0 + 0.1 * g.nrm();
    for (int i = 0; i + 1 < kN; ++i) q.C[i * kN + i + 1] = 0.2 * g.nrm();
    q.l.assign(kN, -kInf);
    q.u.assign(kN, 0);
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j) q.u[i] += q.C[i * kN + j] * zf[j];
    // g = −Cᵀ·(positive) − H z_f: stationarity holds at z_f with y_in > 0 on every row.
    q.g.assign(kN, 0);
    for (int j = 0; j < kN; ++j) {
      for (int k = 0; k < kN; ++k) q.g[j] -= q.H[j * kN + k] * zf[k];
      for (int i = 0; i < kN; ++i) q.g[j] -= q.C[i * kN + j] * (0.5 + i);
    }
    q.lb.assign(kN, -kInf);
    q.ub.assign(kN, kInf);
    const Checked c = solveAndCheck(q, *solver);
    expectOptimal(c);
    for (int i = 0; i < kN; ++i) EXPECT_NEAR(c.y_in[i], 0.5 + i, 1e-6 * (1 + i));
  }
}

TEST_P(QpRandom, NoConstraintActive) {
  auto solver = std::make_unique<Sol>();
  for (int rep = 0; rep < 50; ++rep) {
    SCOPED_TRACE(rep);
    Gen g(12000 + rep);
    Spec s;
    s.n_eq = 0;
    s.n_in = 10;
    DenseQp q = randomQp(g, s);
    // g = −H z_f, and every side is 10 units away from z_f
    std::vector<double> zf(kN);
    for (double& x : zf) x = g.nrm();
    for (int i = 0; i < kN; ++i) {
      q.g[i] = 0;
      for (int j = 0; j < kN; ++j) q.g[i] -= q.H[i * kN + j] * zf[j];
    }
    for (int i = 0; i < q.n_in; ++i) {
      double cz = 0;
      for (int j = 0; j < kN; ++j) cz += q.C[i * kN + j] * zf[j];
      q.l[i] = cz - 10;
      q.u[i] = cz + 10;
    }
    for (int j = 0; j < kN; ++j) {
      q.lb[j] = zf[j] - 10;
      q.ub[j] = zf[j] + 10;
    }
    const Checked c = solveAndCheck(q, *solver);
    expectOptimal(c);
    for (double y : c.y_in) EXPECT_EQ(y, 0.0);
    for (int j = 0; j < kN; ++j) EXPECT_NEAR(c.z[j], zf[j], 1e-9 * 1e4);
  }
}

TEST_P(QpRandom, InfeasibleSets) {
  auto solver = std::make_unique<Sol>();
  for (int rep = 0; rep < 100; ++rep) {
    SCOPED_TRACE(rep);
    Gen g(13000 + rep);
    Spec s;
    s.n_eq = 2;
    s.n_in = 10;
    DenseQp q = randomQp(g, s);
    const int kind = rep % 4;
    if (kind == 0) {  // a·z ≤ 0 and a·z ≥ 1 (rows 0, 1)
      for (int j = 0; j < kN; ++j) q.C[kN + j] = q.C[j];
      q.l[0] = -kInf;
      q.u[0] = 0;
      q.l[1] = 1;
      q.u[1] = kInf;
    } else if (kind == 1) {  // inconsistent dependent equalities
      for (int j = 0; j < kN; ++j) q.A_eq.push_back(q.A_eq[j] - 2 * q.A_eq[kN + j]);
      q.b_eq.push_back(q.b_eq[0] - 2 * q.b_eq[1] + 0.5);
      q.n_eq = 3;
    } else if (kind == 2) {  // bound z_0 ≥ 1 against the row z_0 ≤ 0
      q.lb[0] = 1;
      q.ub[0] = kInf;
      for (int j = 0; j < kN; ++j) q.C[2 * kN + j] = j == 0 ? 1.0 : 0.0;
      q.l[2] = -kInf;
      q.u[2] = 0;
    } else {  // zero row with l > 0
      for (int j = 0; j < kN; ++j) q.C[4 * kN + j] = 0.0;
      q.l[4] = 0.25;
      q.u[4] = kInf;
    }
    expectInfeasible(solveAndCheck(q, *solver));
  }
}

INSTANTIATE_TEST_SUITE_P(ColdForms, QpRandom, ::testing::Values(ColdForm::kRangeSpace, ColdForm::kOrthogonal),
                         [](const ::testing::TestParamInfo<ColdForm>& i) {
                           return i.param == ColdForm::kRangeSpace ? "RangeSpace" : "Orthogonal";
                         });

}  // namespace
}  // namespace keel::qp::test
