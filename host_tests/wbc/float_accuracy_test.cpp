// Single precision (Scalar = float) against double on the recorded controller-tick states
// (host_tests/firmware/recorded/<robot>_ticks.hpp, written by keel-record-ticks from the Simbody
// closed loop; the inputs are stored as floats, so both precisions see bitwise the same q, v).
//
// 1. Generated dynamics. For every recorded state, Data<float> and Data<double> from the same
//    (q, v): M, nle, g, J and Jdot_v of every operational frame, com, Jcom, Ag, Ag_dot_v.
//    Error of a quantity X: e(X) = max_ij |X_f − X_d| / max_ij |X_d| (norm-wise, ∞-norm); for the
//    drifts Jdot_v and Ag_dot_v, which are ~0 at low speed, the denominator adds the size of the
//    terms the generated code sums for them: ‖v‖₂²·1 m (the velocity products) plus G = 9.81 m/s²,
//    times the total mass for Ag_dot_v. G is there because update() gets the drifts from the
//    RNEA pass that also gives nle, whose base acceleration carries the gravity offset
//    R_WBᵀ(0, 0, G) (codegen/src/emit_local.cpp, frameDrifts and momentum_rate): the linear drift
//    is computed as R·a − (0, 0, G) and Ag_dot_v's linear part as R·f_c − (0, 0, m·G), exact in
//    the algebra, a cancellation in rounding. At v = 0 (recorded TRON1 tick 0) Ag_dot_v is then
//    2.8e-14 in double and 1.5e-5 in float instead of 0, 0.70 ε·m·G in both; at TRON1
//    tick 16 (‖v‖² = 2.6e-3) the foot drifts are 1.2e-4 m/s² with a float error of 1.5e-6,
//    1.3 ε_float·G. Against ‖v‖²·1 m alone those were 5e8 and 5.8e-4 "relative" (before
//    2026-12-18 this test left both unasserted for the TRON1 as unexplained).
//    Tolerance: the code is straight-line sums of products along the kinematic tree, so its
//    forward error is bounded by γ_k = kε/(1 − kε) relative to the sum of the magnitudes of the
//    terms (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., §3.1 and eq. 3.4
//    for inner products). k ≤ c·depth: each joint adds one rotation/translation composition
//    (≤ 3 products and 2 sums per entry) and sinCos (≤ 2 ulp), CRBA/RNEA add one sum per body
//    of the subtree. We take k = 16·n_links (n_links ≥ depth, also bounding the subtree sums)
//    and a factor 4 for the cancellation between terms (Σ|terms| / |Σ terms| of M's and nle's
//    entries, measured ≤ 4 relative to the largest entry): tol = 64·n_links·ε_float
//    (TRON1: 12 links → 9.2e-5; G1: 39 → 3.0e-4).
// 2. Controller ticks. A double and a float controller (the recorder's configuration and
//    schedule, wbc_schedule.hpp; the float one with wbc_schedule::floatSettings) tick on the
//    same states. Every float tick must return kOk. Torque errors: max_j |τ_f − τ_d| [N·m] and
//    relative to max_j |τ_d|. Two bounds:
//    (a) the perturbation bound of the QP: at the double solution's working set the solution is
//        that of the KKT system K [z; y] = [−g; b], K = [H Aᵀ; A 0] (A: equalities and active
//        rows), and a backward-stable solve in precision ε gives ‖δz‖/‖z‖ ≲ c·ε·κ₂(K) (Higham
//        §7.1, Thm 7.2). κ₂(K) is computed per tick by SVD in double; we check
//        ‖δz‖∞/‖z‖∞ ≤ 4·ε·κ₂(K), with c = 4 for the data rounding (H, A, b in float: one
//        relative ε each) and the solve.
//    (b) the design accuracy of the float solver: max_j |τ_f − τ_d| ≤ 2¹³ε·max_j |τ_d| = 9.8e-4
//        relative, the relative residual 2¹³ε below which the solver treats a row as dependent
//        (solver.hpp, Tolerances): nothing finer is resolved in float. (a) alone is vacuous here
//        (4εκ₂(K) ≈ 0.5 for κ₂(K) ≈ 1e6), so (b) is the check that can fail.
//    TRON1: all 300 ticks. G1: the double-support ticks before the right foot's force ramp
//    (recorded ticks 0–99), and the ramp and single support (100–299) with (b) on every tick
//    whose final working sets have the same size in both precisions ((a) on all).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cstdio>
#include <keel/conventions.hpp>
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/robots/g1.hpp>
#include <keel/wbc/robots/tron1.hpp>
#include <limits>
#include <memory>

#include "g1_ticks.hpp"
#include "tron1_ticks.hpp"
#include "wbc_schedule.hpp"
#include "controllers.hpp"

namespace {

namespace ws = keel::firmware::wbc_schedule;
constexpr double kEpsF = std::numeric_limits<float>::epsilon();

template <typename S, int N, int NEq, int NIn>
using QpSolver = keel::qp::Solver<S, N, NEq, NIn>;

template <class Init, std::size_t N>
Init initialFromBits(const std::uint64_t (&bits)[N]) {
  static_assert(sizeof(Init) == sizeof(bits), "recording layout");
  Init in;
  double* p = &in.q0[0];
  for (std::size_t i = 0; i < N; ++i) p[i] = ws::fromBits(bits[i]);
  return in;
}

/// max |A_f − A_d| / (max |A_d| + floor) (0/0 = 0).
template <class Af, class Ad>
double relErr(const Af& a_f, const Ad& a_d, double floor = 0) {
  const double den = a_d.cwiseAbs().maxCoeff() + floor;
  const double num = (a_f.template cast<double>() - a_d).cwiseAbs().maxCoeff();
  return den > 0 ? num / den : num;
}

struct DynErr {
  double M = 0, nle = 0, g = 0, J = 0, Jdot_v = 0, com = 0, Jcom = 0, Ag = 0, Ag_dot_v = 0;
  double max() const {
    double m = 0;
    for (double e : {M, nle, g, J, Jdot_v, com, Jcom, Ag, Ag_dot_v}) m = e > m ? e : m;
    return m;
  }
};

template <class Rec, class Robot>
DynErr dynamicsErrors(int n_links) {
  using Df = typename Robot::template Data<float>;
  using Dd = typename Robot::template Data<double>;
  auto df = std::make_unique<Df>();
  auto dd = std::make_unique<Dd>();
  DynErr e;
  auto upd = [](double& m, double x) { m = x > m ? x : m; };
  for (int t = 0; t < Rec::kTicks; ++t) {
    Eigen::Matrix<float, Robot::kNq, 1> qf;
    Eigen::Matrix<float, Robot::kNv, 1> vf;
    for (int i = 0; i < Robot::kNq; ++i) qf[i] = ws::fromBits32(Rec::kQ[t][i]);
    for (int i = 0; i < Robot::kNv; ++i) vf[i] = ws::fromBits32(Rec::kV[t][i]);
    // the controller normalises the quaternion before update(); do the same in each precision
    qf.template segment<4>(3).normalize();
    Eigen::Matrix<double, Robot::kNq, 1> qd = qf.template cast<double>();
    qd.template segment<4>(3).normalize();
    const Eigen::Matrix<double, Robot::kNv, 1> vd = vf.template cast<double>();
    Robot::update(*df, qf, vf);
    Robot::update(*dd, qd, vd);
    // Jdot_v, Ag_dot_v: relative to the size of their terms, |v|²·1 m + G (·total mass for
    // Ag_dot_v), not to the result (header, 1.).
    const double drift = vd.squaredNorm() + keel::kGravity;
    upd(e.M, relErr(df->M, dd->M));
    upd(e.nle, relErr(df->nle, dd->nle));
    upd(e.g, relErr(df->g, dd->g));
    for (int f = 0; f < Robot::OpFrame::kCount; ++f) {
      upd(e.J, relErr(df->J[f], dd->J[f]));
      upd(e.Jdot_v, relErr(df->Jdot_v[f], dd->Jdot_v[f], drift));
    }
    upd(e.com, relErr(df->com, dd->com));
    upd(e.Jcom, relErr(df->Jcom, dd->Jcom));
    upd(e.Ag, relErr(df->Ag, dd->Ag));
    upd(e.Ag_dot_v, relErr(df->Ag_dot_v, dd->Ag_dot_v, Robot::kTotalMass * drift));
  }
  std::printf("dynamics float vs double (max over %d states, relative to max|X|): M %.2e nle %.2e g %.2e "
              "J %.2e Jdot_v %.2e com %.2e Jcom %.2e Ag %.2e Ag_dot_v %.2e; tol 64·%d·ε = %.2e\n",
              Rec::kTicks, e.M, e.nle, e.g, e.J, e.Jdot_v, e.com, e.Jcom, e.Ag, e.Ag_dot_v, n_links,
              64.0 * n_links * kEpsF);
  return e;
}

struct Tron1Rec {
  static constexpr int kTicks = keel::firmware::recorded::tron1::kTicks;
  static constexpr auto& kQ = keel::firmware::recorded::tron1::kQ;
  static constexpr auto& kV = keel::firmware::recorded::tron1::kV;
};
struct G1Rec {
  static constexpr int kTicks = keel::firmware::recorded::g1::kTicks;
  static constexpr auto& kQ = keel::firmware::recorded::g1::kQ;
  static constexpr auto& kV = keel::firmware::recorded::g1::kV;
};

struct Tron1Robot : keel::wbc::Tron1Robot {
  using OpFrame = keel::tron1::OpFrame;
};
struct G1Robot : keel::wbc::G1Robot {
  using OpFrame = keel::g1::OpFrame;
};

TEST(FloatAccuracy, Tron1GeneratedDynamics) {
  const int n_links = keel::tron1::kNumLinks;
  const DynErr e = dynamicsErrors<Tron1Rec, Tron1Robot>(n_links);
  EXPECT_LE(e.max(), 64.0 * n_links * kEpsF);
  EXPECT_GT(e.M, 0.0);  // the float path is really float
}

TEST(FloatAccuracy, G1GeneratedDynamics) {
  const int n_links = keel::g1::kNumLinks;
  const DynErr e = dynamicsErrors<G1Rec, G1Robot>(n_links);
  EXPECT_LE(e.max(), 64.0 * n_links * kEpsF);
  EXPECT_GT(e.M, 0.0);
}

/// κ₂ of the KKT matrix [H Aᵀ; A 0] at the double controller's final working set.
template <class Ctrl>
double kktCondition(const Ctrl& c) {
  const auto& P = c.formulation.problem;
  const auto& R = c.formulation.result;
  const int n = P.n;
  int m = P.n_eq;
  for (int i = 0; i < P.n_in; ++i) m += R.active_in[i] != keel::qp::ActiveSide::kInactive;
  for (int j = 0; j < n; ++j) m += R.active_bnd[j] != keel::qp::ActiveSide::kInactive;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = P.H.topLeftCorner(n, n);
  int r = n;
  for (int i = 0; i < P.n_eq; ++i, ++r) K.block(r, 0, 1, n) = P.A_eq.block(i, 0, 1, n);
  for (int i = 0; i < P.n_in; ++i)
    if (R.active_in[i] != keel::qp::ActiveSide::kInactive) K.block(r++, 0, 1, n) = P.C.block(i, 0, 1, n);
  for (int j = 0; j < n; ++j)
    if (R.active_bnd[j] != keel::qp::ActiveSide::kInactive) K(r++, j) = 1;
  K.topRightCorner(n, m) = K.bottomLeftCorner(m, n).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(K);
  const auto& s = svd.singularValues();
  return s[0] / s[s.size() - 1];
}

struct TickErr {
  int ticks = 0, bad = 0, other_w = 0;
  double tau_abs = 0, tau_rel = 0, z_rel = 0, z_bound_ratio = 0, kappa_min = 1e300, kappa_max = 0;
};

template <class CtrlD, class CtrlF, class Rec, class Init, class Configure, class Schedule>
TickErr controllerErrors(CtrlD& cd, CtrlF& cf, const Init& in, int first_tick, int ticks, Configure configure,
                         Schedule schedule, int checked_from = 0, bool design_bound_needs_same_w = false) {
  configure(cd, in);
  configure(cf, in);
  ws::floatSettings(cf);
  TickErr e;
  for (int t = 0; t < ticks; ++t) {
    typename CtrlF::ConfigVector qf;
    typename CtrlF::TangentVector vf;
    for (int i = 0; i < CtrlF::kNq; ++i) qf[i] = ws::fromBits32(Rec::kQ[t][i]);
    for (int i = 0; i < CtrlF::kNv; ++i) vf[i] = ws::fromBits32(Rec::kV[t][i]);
    schedule(cd, in, first_tick + t);
    schedule(cf, in, first_tick + t);
    const auto& od = cd.tick(qf.template cast<double>(), vf.template cast<double>());
    const auto& of = cf.tick(qf, vf);
    if (t < checked_from) continue;  // run-in: both controllers warm up on the same states
    ++e.ticks;
    EXPECT_EQ(od.status, keel::wbc::ControllerStatus::kOk) << "double, tick " << t;
    if (of.status != keel::wbc::ControllerStatus::kOk) {
      ++e.bad;
      ADD_FAILURE() << "float tick " << t << ": " << keel::wbc::toString(of.status) << " / "
                    << keel::qp::toString(of.qp_status);
      continue;
    }
    const double ea = (of.tau.template cast<double>() - od.tau).cwiseAbs().maxCoeff();
    const double er = ea / od.tau.cwiseAbs().maxCoeff();
    const int n = cd.formulation.problem.n;
    const double ez = (cf.formulation.result.z.head(n).template cast<double>() - cd.formulation.result.z.head(n)).cwiseAbs().maxCoeff() /
                      cd.formulation.result.z.head(n).cwiseAbs().maxCoeff();
    const double kappa = kktCondition(cd);
    const double bound = 4.0 * kEpsF * kappa;
    EXPECT_LE(ez, bound) << "tick " << t << " κ(K) " << kappa;
    // (b) presumes both precisions end on the same working set; where float resolves a
    // degenerate or near-zero-multiplier choice of rows differently (a multiplier within
    // ε·max|μ| of 0, solver.hpp negativeMultiplier()), only the perturbation bound (a) applies.
    const bool same_w = cd.formulation.result.working_set_size == cf.formulation.result.working_set_size;
    if (!design_bound_needs_same_w || same_w) {
      EXPECT_LE(er, 8192.0 * kEpsF) << "tick " << t << ": |Δτ| " << ea << " N·m";
    } else {
      ++e.other_w;
      std::printf("tick %d: working sets %d (double) / %d (float): |Δτ| %.3e N·m (%.2e of max|τ|), "
                  "‖Δz‖∞/‖z‖∞ %.2e = %.3f of 4εκ(K)\n",
                  t, cd.formulation.result.working_set_size, cf.formulation.result.working_set_size, ea, er, ez,
                  ez / bound);
    }
    e.tau_abs = ea > e.tau_abs ? ea : e.tau_abs;
    e.tau_rel = er > e.tau_rel ? er : e.tau_rel;
    e.z_rel = ez > e.z_rel ? ez : e.z_rel;
    e.z_bound_ratio = ez / bound > e.z_bound_ratio ? ez / bound : e.z_bound_ratio;
    e.kappa_min = kappa < e.kappa_min ? kappa : e.kappa_min;
    e.kappa_max = kappa > e.kappa_max ? kappa : e.kappa_max;
  }
  std::printf("controller float vs double over %d ticks: %d not ok, %d on another working set; max |Δτ| %.3e N·m, max |Δτ|/max|τ| %.3e, "
              "max ‖Δz‖∞/‖z‖∞ %.3e (≤ %.3f of 4εκ(K)), κ₂(K) in [%.2e, %.2e]\n",
              e.ticks, e.bad, e.other_w, e.tau_abs, e.tau_rel, e.z_rel, e.z_bound_ratio, e.kappa_min, e.kappa_max);
  return e;
}

TEST(FloatAccuracy, Tron1ControllerTicks) {
  namespace rec = keel::firmware::recorded::tron1;
  using CtrlD = keel::test::Tron1Controller<double>;  // both compiled once (controllers.hpp)
  using CtrlF = keel::test::Tron1Controller<float>;
  auto cd = std::make_unique<CtrlD>();
  auto cf = std::make_unique<CtrlF>();
  const auto in = initialFromBits<ws::Tron1Initial>(rec::kInitial);
  const TickErr e = controllerErrors<CtrlD, CtrlF, Tron1Rec>(
      *cd, *cf, in, rec::kFirstTick, rec::kTicks,
      [](auto& c, const ws::Tron1Initial& i) { ws::tron1Configure<keel::tron1::OpFrame>(c, i); },
      [](auto& c, const ws::Tron1Initial& i, int k) { ws::tron1Schedule(c, i, k); });
  EXPECT_EQ(e.bad, 0);
  EXPECT_EQ(e.ticks, rec::kTicks);
}

TEST(FloatAccuracy, G1ControllerTicksDoubleSupport) {
  namespace rec = keel::firmware::recorded::g1;
  using CtrlD = keel::test::G1Controller<>;  // both compiled once (controllers.hpp)
  using CtrlF = keel::test::G1Controller<keel::wbc::WeightedPolicy, keel::wbc::NullClock, float>;
  auto cd = std::make_unique<CtrlD>();
  auto cf = std::make_unique<CtrlF>();
  const auto in = initialFromBits<ws::G1Initial>(rec::kInitial);
  static_assert(rec::kFirstTick + 100 <= ws::kG1LiftOffTick, "ticks 0–99 are in double support");
  const TickErr e = controllerErrors<CtrlD, CtrlF, G1Rec>(
      *cd, *cf, in, rec::kFirstTick, 100,
      [](auto& c, const ws::G1Initial& i) { ws::g1Configure<keel::g1::OpFrame>(c, i); },
      [](auto& c, const ws::G1Initial& i, int k) { ws::g1Schedule<keel::g1::OpFrame>(c, i, k); });
  EXPECT_EQ(e.bad, 0);
}

}  // namespace

namespace {

// The G1 float controller through the right foot's lift-off ramp and single support (recorded
// ticks 100–299, after the 100 double-support ticks of the test above as run-in). It failed from
// tick 152 on (kInfeasible / kNumericalFailure: the unloaded foot's forces, computed as rounding
// noise −D⁻¹A_fᵀμ ≈ 6e-2 N, made GI add the degenerate rows that pin them) until the held
// points' force columns left the coupling rows (wbc/constraints/held_forces.hpp).
TEST(FloatAccuracy, G1ControllerTicksRampAndSingleSupport) {
  namespace rec = keel::firmware::recorded::g1;
  using CtrlD = keel::test::G1Controller<>;
  using CtrlF = keel::test::G1Controller<keel::wbc::WeightedPolicy, keel::wbc::NullClock, float>;
  auto cd = std::make_unique<CtrlD>();
  auto cf = std::make_unique<CtrlF>();
  const auto in = initialFromBits<ws::G1Initial>(rec::kInitial);
  static_assert(rec::kFirstTick + rec::kTicks > ws::kG1LiftOffTick + 100, "the window reaches single support");
  const TickErr e = controllerErrors<CtrlD, CtrlF, G1Rec>(
      *cd, *cf, in, rec::kFirstTick, rec::kTicks,
      [](auto& c, const ws::G1Initial& i) { ws::g1Configure<keel::g1::OpFrame>(c, i); },
      [](auto& c, const ws::G1Initial& i, int k) { ws::g1Schedule<keel::g1::OpFrame>(c, i, k); }, 100, true);
  EXPECT_EQ(e.bad, 0);
  EXPECT_EQ(e.ticks, rec::kTicks - 100);
  // Single support must be reached: one foot's 4 sole points are held at zero force at the end.
  int held = 0;
  for (int c = 0; c < CtrlD::kNc; ++c) held += cd->contacts.forceHeldAtZero(c) ? 1 : 0;
  EXPECT_EQ(held, 4);
}

}  // namespace
