// The solver's presolve (solver.hpp (9)): rows of C implied by another row and sign-known
// variables are set aside (not priced) and verified at the end; a set-aside row found violated
// brings them all back (the fallback). References: hand-derived implications on small cases,
// the construction of `hard`'s near-duplicate rows in ../shared/qp/FORMAT.md, the presolve-off
// solve and the long-double KKT check (kkt_check.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "fixture_io.hpp"
#include "keel/qp/solver.hpp"
#include "kkt_check.hpp"

namespace keel::qp::test {
namespace {

constexpr int kN = 3, kNI = 4;
using S3 = Solver<double, kN, 1, kNI>;
using P3 = Problem<double, kN, 1, kNI>;
using R3 = Result<double, kN, 1, kNI>;
const double kInf = std::numeric_limits<double>::infinity();

// min ½|z − z_t|² over z = (x, y, w) with the rows given; no equalities, no bounds.
struct Small {
  DenseQp q;
  explicit Small(double xt, double yt, double wt) {
    q.n = kN;
    q.H = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    q.g = {-xt, -yt, -wt};
    q.lb.assign(kN, -kInf);
    q.ub.assign(kN, kInf);
  }
  Small& row(double a0, double a1, double a2, double l, double u) {
    q.C.insert(q.C.end(), {a0, a1, a2});
    q.l.push_back(l);
    q.u.push_back(u);
    ++q.n_in;
    return *this;
  }
};

struct Solved {
  Status status;
  int set_aside;
  std::vector<double> z, y_in;
  KktResiduals kkt;
};

Solved solve(const DenseQp& q, bool presolve, double tol_primal = 1e-9) {
  auto s = std::make_unique<S3>();
  auto p = std::make_unique<P3>();
  auto r = std::make_unique<R3>();
  EXPECT_TRUE(toProblem(q, *p));
  Settings st;
  st.set_aside_implied_rows = presolve;
  st.tol_primal = tol_primal;
  Solved out;
  out.status = s->solve(*p, st, *r);
  out.set_aside = s->impliedRows();
  out.z.assign(r->z.data(), r->z.data() + q.n);
  out.y_in.assign(r->y_in.data(), r->y_in.data() + q.n_in);
  out.kkt = kktResiduals(q, out.z, {}, out.y_in, std::vector<double>(r->y_bnd.data(), r->y_bnd.data() + q.n));
  return out;
}

// Solved with and without the presolve: both optimal, KKT ≤ 1e-8, the same z (unique optimum);
// returns the number of rows set aside.
int setAsideCount(const DenseQp& q) {
  const Solved a = solve(q, true), b = solve(q, false);
  EXPECT_EQ(a.status, Status::kOptimal) << toString(a.status);
  EXPECT_EQ(b.status, Status::kOptimal) << toString(b.status);
  EXPECT_EQ(b.set_aside, 0);
  EXPECT_LE(double(a.kkt.worst()), 1e-12);
  for (int j = 0; j < kN; ++j) EXPECT_NEAR(a.z[j], b.z[j], 1e-12);
  return a.set_aside;
}

TEST(QpPresolve, RowDominatedThroughASignKnownColumn) {
  // y ≥ 0 (row 0); x + y ≤ 1 (row 1) and x + 2y ≤ 1 (row 2): row 2 − row 1 = y ≥ 0, so row 2
  // implies row 1. Target (2, 0.5, 0): the optimum is on row 2 only.
  Small c(2, 0.5, 0);
  c.row(0, 1, 0, 0, kInf).row(1, 1, 0, -kInf, 1).row(1, 2, 0, -kInf, 1);
  EXPECT_EQ(setAsideCount(c.q), 1);
  const Solved a = solve(c.q, true);
  EXPECT_EQ(a.y_in[1], 0.0);  // the set-aside row carries no multiplier
  // projection of (2, 0.5) onto x + 2y = 1: (2, 0.5) − (2 + 1 − 1)/5·(1, 2) = (1.6, −0.3) has
  // y < 0, so y = 0 is active too: the optimum is (1, 0, 0).
  EXPECT_NEAR(a.z[0], 1.0, 1e-12);
  EXPECT_NEAR(a.z[1], 0.0, 1e-12);
  // The same pair, the sign source written as −y ≤ 0 (negative coefficient, upper side).
  Small d(2, 0.5, 0);
  d.row(0, -1, 0, -kInf, 0).row(1, 1, 0, -kInf, 1).row(1, 2, 0, -kInf, 1);
  EXPECT_EQ(setAsideCount(d.q), 1);
  // y ≤ 0 instead: then x + y ≥ x + 2y, row 1 implies row 2.
  Small e(2, -0.5, 0);
  e.row(0, 1, 0, -kInf, 0).row(1, 1, 0, -kInf, 1).row(1, 2, 0, -kInf, 1);
  EXPECT_EQ(setAsideCount(e.q), 1);
  EXPECT_EQ(solve(e.q, true).y_in[2], 0.0);
}

TEST(QpPresolve, NothingSetAsideWithoutAProof) {
  // No sign source for y: x + y ≤ 1 and x + 2y ≤ 1 cross at y = 0.
  Small a(2, 0.5, 0);
  a.row(1, 1, 0, -kInf, 1).row(1, 2, 0, -kInf, 1);
  EXPECT_EQ(setAsideCount(a.q), 0);
  // Signs known (y ≥ 0, w ≥ 0) but the differences disagree: row 2 − row 1 = y − w.
  Small b(2, 0.5, 0.5);
  b.row(0, 1, 0, 0, kInf).row(0, 0, 1, 0, kInf).row(1, 1, 2, -kInf, 1).row(1, 2, 1, -kInf, 1);
  EXPECT_EQ(setAsideCount(b.q), 0);
  // The tighter row has the larger bound: x + 2y ≤ 2 does not imply x + y ≤ 1 (y ≥ 0).
  Small c(2, 0.5, 0);
  c.row(0, 1, 0, 0, kInf).row(1, 1, 0, -kInf, 1).row(1, 2, 0, -kInf, 2);
  EXPECT_EQ(setAsideCount(c.q), 0);
  // Two-sided rows that each bound the other on one side only.
  Small d(3, 0, 0);
  d.row(1, 1, 0, -1, 2).row(1, 1, 0, -2, 1);
  EXPECT_EQ(setAsideCount(d.q), 0);
}

TEST(QpPresolve, IdenticalRowsKeepTheTighterInterval) {
  // x + y in [−1, 1] and in [−2, 2]: the wider one is set aside.
  Small a(3, 0, 0);
  a.row(1, 1, 0, -2, 2).row(1, 1, 0, -1, 1);
  EXPECT_EQ(setAsideCount(a.q), 1);
  EXPECT_EQ(solve(a.q, true).y_in[0], 0.0);
  // Equal rows and bounds: exactly one of them is set aside, whichever; the kept one is active.
  Small b(3, 0, 0);
  b.row(1, 1, 0, -kInf, 1).row(1, 1, 0, -kInf, 1).row(1, 1, 0, -kInf, 1);
  EXPECT_EQ(setAsideCount(b.q), 2);
  const Solved s = solve(b.q, true);
  EXPECT_NEAR(s.z[0], 2.0, 1e-12);  // projection of (3, 0) onto x + y = 1: (2, −1)
  EXPECT_NEAR(s.z[1], -1.0, 1e-12);
  EXPECT_NEAR(s.y_in[0] + s.y_in[1] + s.y_in[2], 1.0, 1e-12);  // (z − z_t) + y·(1, 1) = 0
}

TEST(QpPresolve, SetAsideRowViolatedAtTheEndIsPricedAgain) {
  // The sign source y ≥ 0 holds only to tolerance (tol_primal = 1e-3; the target has y = −5e-4),
  // and the row x + 1e6·y ≤ 1 that implies x + 1e-6·y ≤ 1 for y ≥ 0 is slack at that y. The
  // set-aside row is violated by 0.5 there: it must be priced again (and becomes active).
  Small c(1.5, -5e-4, 0);
  c.row(0, 1, 0, 0, kInf).row(1, 1e-6, 0, -kInf, 1).row(1, 1e6, 0, -kInf, 1);
  const Solved on = solve(c.q, true, 1e-3), off = solve(c.q, false, 1e-3);
  ASSERT_EQ(on.status, Status::kOptimal) << toString(on.status);
  ASSERT_EQ(off.status, Status::kOptimal) << toString(off.status);
  EXPECT_EQ(on.set_aside, 0);  // brought back
  // Projection of the target onto x + 1e-6·y = 1 (y stays at −5e-4, inside the tolerance).
  const double a1 = 1e-6, r = (1.5 + a1 * -5e-4 - 1) / (1 + a1 * a1);
  EXPECT_NEAR(on.z[0], 1.5 - r, 1e-12);
  EXPECT_NEAR(on.z[1], -5e-4 - r * a1, 1e-15);
  for (int j = 0; j < kN; ++j) EXPECT_EQ(on.z[j], off.z[j]);
  EXPECT_GT(on.y_in[1], 0.0);
}

// `hard` (FORMAT.md §6: rows 69+k are rows 0–39 again with the fz coefficient times 1 + ε_k,
// ε_k ≠ 0, and fz ≥ 0 by the one-entry rows 5c+4): of each friction-pyramid pair one row is the
// tighter for every fz ≥ 0, so exactly one per pair is set aside. The pairs are counted here from
// the data, as FORMAT.md describes them; the one-entry twins (rows 5c+4) are parallel, not
// dominated through a sign, and are kept.
TEST(QpPresolve, HardFamilyPyramidTwins) {
  InstanceFile f;
  std::string err;
  ASSERT_TRUE(readInstances(std::string(KEEL_QP_FIXTURES_DIR) + "/wbcA_hard.bin", f, &err)) << err;
  ASSERT_EQ(f.n_in, 109);
  using S = Solver<double, 59, 18, 109>;
  auto solver = std::make_unique<S>();
  auto off = std::make_unique<S>();
  auto prob = std::make_unique<S::ProblemType>();
  auto res = std::make_unique<S::ResultType>();
  Settings st, st_off;
  st.warm_start = st_off.warm_start = false;
  st.cold_form = st_off.cold_form = ColdForm::kRangeSpace;  // the GI iteration counts of solver.hpp (9)
  st_off.set_aside_implied_rows = false;
  long iters_on = 0, iters_off = 0;
  for (std::size_t k = 0; k < f.qps.size(); ++k) {
    SCOPED_TRACE("hard instance " + std::to_string(k));
    const DenseQp& q = f.qps[k];
    int expected = 0;
    for (int i = 0; i < 40; ++i) {
      int nnz = 0, differ = 0, col = -1;
      for (int j = 0; j < q.n; ++j) {
        const double a = q.C[i * q.n + j], b = q.C[(69 + i) * q.n + j];
        nnz += a != 0;
        if (a != b) differ += 1, col = j;
      }
      if (nnz < 2) continue;
      ASSERT_EQ(differ, 1);
      // the differing column has a one-entry row with l ≥ 0 (fz ≥ fz_min ≥ 0)
      bool sign_known = false;
      for (int r = 0; r < q.n_in; ++r) {
        int rn = 0;
        for (int j = 0; j < q.n; ++j) rn += q.C[r * q.n + j] != 0;
        sign_known = sign_known || (rn == 1 && q.C[r * q.n + col] > 0 && q.l[r] >= 0);
      }
      expected += sign_known && q.u[i] == q.u[69 + i] && q.l[i] == -kInf && q.l[69 + i] == -kInf;
    }
    ASSERT_TRUE(toProblem(q, *prob));
    ASSERT_EQ(solver->solve(*prob, st, *res), Status::kOptimal);
    EXPECT_EQ(expected, 32);
    EXPECT_EQ(solver->impliedRows(), expected);
    iters_on += res->iterations;
    std::vector<double> z(res->z.data(), res->z.data() + q.n), ye(res->y_eq.data(), res->y_eq.data() + q.n_eq),
        yi(res->y_in.data(), res->y_in.data() + q.n_in), yb(res->y_bnd.data(), res->y_bnd.data() + q.n);
    EXPECT_LE(double(kktResiduals(q, z, ye, yi, yb).worst()), 1e-8);
    ASSERT_EQ(off->solve(*prob, st_off, *res), Status::kOptimal);
    iters_off += res->iterations;
  }
  // What the presolve is for: GI no longer swaps twins in and out (measured: 8 150 → 7 240).
  EXPECT_LT(iters_on, iters_off);
}

}  // namespace
}  // namespace keel::qp::test
