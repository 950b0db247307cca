// The four alternative formulations (hierarchical QP, WBIC, WBLC, momentum-based) on the G1 with
// the generated dynamics and Keel's QP solver, checked independently of their own algebra:
//   dynamics   M v̇ + h = Sᵀτ + J_cᵀ f through the generated RNEA (not the CRBA M / nle they use);
//   centroidal A_G v̇ + Ȧ_G v = W_g + Σ_c [f_c; (p_c − c) × f_c] from the contact positions;
//   HQP        higher-priority rows are unchanged by whatever a lower level asks (residuals and
//              the CoM acceleration identical), and a lower level is optimal in the null space of
//              the higher ones: KKT of the recorded level QP in long double, and the projected
//              gradient of its objective on an independently computed null space (FullPivLU);
//   WBIC       the projection: contact rows exact, task rows in priority order exact when the
//              stack has the rank for them;
//   all        the same fallback contract as the weighted QP (no allocation per tick: alloc_test.cpp).
// The weighted path through the policy interface equals the direct WeightedFormulation assembly
// bit for bit.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/formulations/hierarchical_policy.hpp>
#include <keel/wbc/formulations/momentum_policy.hpp>
#include <keel/wbc/formulations/wbic_policy.hpp>
#include <keel/wbc/formulations/wblc_policy.hpp>
#include <keel/wbc/robots/g1.hpp>
#include <memory>
#include <random>

#include "controllers.hpp"
#include "g1_formulation_controller.hpp"
#include "g1_stance.hpp"

namespace {

using keel::wbc::ControllerStatus;
using keel::wbc::G1Robot;
namespace g1 = keel::g1;
namespace w = keel::wbc;
using OpFrame = g1::OpFrame;
constexpr int kNj = g1::kNj, kNv = g1::kNv, kNq = g1::kNq;
using ConfigVector = Eigen::Matrix<double, kNq, 1>;
using TangentVector = Eigen::Matrix<double, kNv, 1>;

template <typename S, int N, int NEq, int NIn>
using QpSolver = keel::qp::Solver<S, N, NEq, NIn>;
using CtrlW = keel::test::G1Controller<>;  // compiled once (controllers.hpp)

/// The other formulations: keel-sim's controller with the kind fixed (g1_formulation_controller.hpp).
template <w::FormulationKind K>
using CtrlK = keel::test::G1FormulationController<K>;
using CtrlH = CtrlK<w::FormulationKind::kHierarchical>;
using CtrlI = CtrlK<w::FormulationKind::kWbic>;
using CtrlL = CtrlK<w::FormulationKind::kWblc>;
using CtrlM = CtrlK<w::FormulationKind::kMomentum>;

ConfigVector nominalStance() { return keel::test::g1NominalStance(0.0); }

template <class C>
void configure(C& c, const ConfigVector& q) {
  keel::test::g1ConfigureStance(c, q, Eigen::Vector3d(0.01, -0.005, -0.01));
}

void perturbedState(int k, ConfigVector& q, TangentVector& v) { keel::test::g1PerturbedStance(k, q, v); }

/// Full dynamics through RNEA: max |RNEA(q, v, v̇) − Sᵀτ − J_cᵀ f|.
template <class C>
double dynamicsResidual(const C& c, const ConfigVector& q, const TangentVector& v) {
  const auto& out = c.output();
  ConfigVector qn = q;
  qn.segment<4>(3).normalize();
  auto d = std::make_unique<g1::Data<double>>();
  g1::update(*d, qn, v);
  auto dr = std::make_unique<g1::Data<double>>();
  TangentVector tau_full;
  g1::rnea(*dr, qn, v, out.vdot, tau_full);
  TangentVector rhs = TangentVector::Zero();
  rhs.tail<kNj>() = out.tau;
  for (int k = 0; k < 8; ++k)
    rhs += d->J[OpFrame::left_contact_0 + k].topRows<3>().transpose() * out.f.template segment<3>(3 * k);
  return (tau_full - rhs).cwiseAbs().maxCoeff();
}

/// Friction pyramid, unilateral, contact acceleration (when exact), torque limits.
template <class C>
void checkPhysics(const C& c, const ConfigVector& q, const TangentVector& v, double contact_tol) {
  const auto& out = c.output();
  auto d = std::make_unique<g1::Data<double>>();
  ConfigVector qn = q;
  qn.segment<4>(3).normalize();
  g1::update(*d, qn, v);
  const double mup = 0.7 / std::sqrt(2.0);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d f = out.f.template segment<3>(3 * k);
    if (!c.contacts.groupInContact(k / 4)) {
      EXPECT_LT(f.norm(), 1e-8) << k;
      continue;
    }
    EXPECT_LE(std::abs(f.x()), mup * f.z() + 1e-7) << k;
    EXPECT_LE(std::abs(f.y()), mup * f.z() + 1e-7) << k;
    EXPECT_GE(f.z(), -1e-7) << k;
    const int fr = OpFrame::left_contact_0 + k;
    const Eigen::Vector3d acc = d->J[fr].topRows<3>() * out.vdot + d->Jdot_v[fr].head<3>();
    if (contact_tol > 0) EXPECT_LT(acc.cwiseAbs().maxCoeff(), contact_tol) << k;
  }
  for (int j = 0; j < kNj; ++j) EXPECT_LE(std::abs(out.tau[j]), g1::kEffortLimit[j] + 1e-6) << j;
}

template <class C>
void runPerturbed(double dyn_tol, double contact_tol) {
  auto c = std::make_unique<C>();
  ConfigVector q;
  TangentVector v;
  perturbedState(0, q, v);
  configure(*c, q);
  for (int k = 0; k < 6; ++k) {
    perturbedState(k, q, v);
    const auto& out = c->tick(q, v);
    ASSERT_EQ(out.status, ControllerStatus::kOk) << k << " " << w::toString(out.status) << " qp "
                                                 << keel::qp::toString(out.qp_status);
    EXPECT_FALSE(out.torque_clamped) << k;
    EXPECT_LT(dynamicsResidual(*c, q, v), dyn_tol) << k;
    checkPhysics(*c, q, v, contact_tol);
  }
}

TEST(G1Formulations, HierarchicalSatisfiesDynamicsAndConstraints) { runPerturbed<CtrlH>(1e-8, 1e-8); }
TEST(G1Formulations, WbicSatisfiesFullDynamics) { runPerturbed<CtrlI>(1e-9, 0); }
TEST(G1Formulations, WblcSatisfiesDynamicsAndConstraints) { runPerturbed<CtrlL>(1e-8, 0); }
TEST(G1Formulations, MomentumSatisfiesDynamicsAndConstraints) { runPerturbed<CtrlM>(1e-8, 1e-8); }

TEST(G1Formulations, MomentumCentroidalDynamicsHold) {
  // A q̈ + Ȧ q̇ = W_g + Σ_c [f_c; (p_c − c) × f_c], and f_c = U_c ρ_c with ρ ≥ 0.
  auto c = std::make_unique<CtrlM>();
  ConfigVector q;
  TangentVector v;
  perturbedState(1, q, v);
  configure(*c, q);
  const auto& out = c->tick(q, v);
  ASSERT_EQ(out.status, ControllerStatus::kOk);
  auto d = std::make_unique<g1::Data<double>>();
  ConfigVector qn = q;
  qn.segment<4>(3).normalize();
  g1::update(*d, qn, v);
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  wrench[2] = -g1::kTotalMass * 9.81;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d f = out.f.segment<3>(3 * k);
    wrench.head<3>() += f;
    wrench.tail<3>() += (d->p_WF[OpFrame::left_contact_0 + k] - d->com).cross(f);
  }
  const Eigen::Matrix<double, 6, 1> hdot = d->Ag * out.vdot + d->Ag_dot_v;
  EXPECT_LT((hdot - wrench).cwiseAbs().maxCoeff(), 1e-9) << (hdot - wrench).transpose();
  const auto& z = c->policy().result.z;
  for (int i = kNv; i < kNv + 32; ++i) EXPECT_GE(z[i], -1e-9) << i;
  // Newton: Σ f + m g = m c̈ with c̈ = J_com v̇ + J̇_com v (a second, independent route)
  const Eigen::Vector3d cdd = d->Jcom * out.vdot + d->Jcom_dot_v;
  EXPECT_LT((wrench.head<3>() - g1::kTotalMass * cdd).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(G1Formulations, EdgeIntensityNormSplitsIntoNormalAndTangential) {
  // The identity behind the momentum policy's load-shared term (momentum_policy.hpp): for the
  // 4-edge pyramid, the least-norm intensities ρ = Uᵀ(UUᵀ)⁻¹ f of a force inside the cone have
  // ‖ρ‖² = f_n²/4 + ‖f_t‖²/(2μ²), for any μ and contact frame. Checked on random forces and frames
  // against the pseudo-inverse computed here.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const double mu = 0.3 + 0.5 * (u(rng) + 1);
    const Eigen::Matrix3d R = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                                  .toRotationMatrix();
    const Eigen::Matrix<double, 3, 4> U = w::frictionConeEdges<double, 4>(mu, R);
    const double fn = 10 + 100 * (u(rng) + 1);
    const Eigen::Vector2d ft_c = 0.5 * mu * fn * Eigen::Vector2d(u(rng), u(rng)) / std::sqrt(2.0);  // inside
    const Eigen::Vector3d f = R * Eigen::Vector3d(ft_c.x(), ft_c.y(), fn);
    const Eigen::Matrix<double, 4, 1> rho = U.transpose() * (U * U.transpose()).inverse() * f;
    ASSERT_LT((U * rho - f).cwiseAbs().maxCoeff(), 1e-9 * fn);
    EXPECT_GT(rho.minCoeff(), 0.0) << trial;
    const double ref = fn * fn / 4 + ft_c.squaredNorm() / (2 * mu * mu);
    EXPECT_NEAR(rho.squaredNorm(), ref, 1e-12 * ref) << trial;
  }
}

TEST(G1Formulations, MomentumLoadSharedTangentialForcesFollowTheNormalLoads) {
  // As the weighted QP's test (g1_stance_test.cpp): a lateral CoM acceleration reference of
  // 0.8 m/s² at rest, so the feet carry unequal loads and a net tangential force ≈ 27 N. With the
  // uniform ρ regularisation the lighter foot uses a much larger fraction of its friction; with
  // the load-shared term (2μ² w_c on every ρ of point c) both feet use the same fraction.
  const ConfigVector q = nominalStance();
  const TangentVector v = TangentVector::Zero();
  auto d = std::make_unique<g1::Data<double>>();
  g1::update(*d, q, v);
  double foot_off[2], foot_on[2];  // per foot: |Σ f_t| / Σ f_n
  for (double wt : {0.0, 1e-2}) {
    auto c = std::make_unique<CtrlM>();
    configure(*c, q);
    c->regularisation.weight_tangential_share = wt;
    c->com.c_ref = d->com;
    c->com.cdd_ref = Eigen::Vector3d(0, 0.8, 0);
    for (int k = 0; k < 5; ++k) ASSERT_EQ(c->tick(q, v).status, ControllerStatus::kOk);
    checkPhysics(*c, q, v, 1e-8);
    double fz[2];
    keel::test::g1FootLoads(c->output().f, wt == 0 ? foot_off : foot_on, fz);
    EXPECT_GT(std::max(fz[0], fz[1]), 2 * std::min(fz[0], fz[1])) << "w " << wt;  // unequal loads
  }
  EXPECT_GT(std::max(foot_off[0], foot_off[1]), 2 * std::min(foot_off[0], foot_off[1]));
  EXPECT_NEAR(foot_on[0], foot_on[1], 0.05 * std::max(foot_on[0], foot_on[1]));
}

TEST(G1Formulations, WbicProjectionRespectsPriorities) {
  auto c = std::make_unique<CtrlI>();
  ConfigVector q;
  TangentVector v;
  perturbedState(2, q, v);
  configure(*c, q);
  ASSERT_EQ(c->tick(q, v).status, ControllerStatus::kOk);
  const auto& qdd = c->policy().projection.qdd;
  const auto& R = c->rows;
  // contact rows exact (12 independent rows), then CoM (3) and pelvis orientation (3): 18 ≤ 35;
  // the contact target with the policy's contact damping: J_c q̈ = −J̇_c q̇ − K_d J_c q̇ (both
  // feet in contact: every no-slip row is a motion row; here J_c q̇ = 0, ContactDamping below)
  const Eigen::Matrix<double, 12, 1> xdd_c = R.no_slip.lower - c->policy().contact_kd * (R.no_slip.A_v * v);
  EXPECT_LT((R.no_slip.A_v * qdd - xdd_c).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((R.com.A_v * qdd - R.com.b).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((R.frame[0].A_v.topRows(3) * qdd - R.frame[0].b.head(3)).cwiseAbs().maxCoeff(), 1e-8);
  // the posture (29 rows in the remaining 17 dimensions) is not achievable: nonzero residual
  EXPECT_GT((R.posture.A_v * qdd - R.posture.b).norm(), 1e-6);
  // N spans the remaining freedom: J_c N = 0
  const Eigen::Matrix<double, 12, kNv> JcN = R.no_slip.A_v * c->policy().projection.nullSpaceProjector();
  EXPECT_LT(JcN.cwiseAbs().maxCoeff(), 1e-9);
  // the relaxation only corrects the floating base: joint accelerations are q̈_cmd's
  EXPECT_EQ((c->output().vdot.tail<kNj>() - qdd.tail<kNj>()).cwiseAbs().maxCoeff(), 0.0);
}

/// A task lying entirely in the null space of the higher ones adds nothing to the projection: a
/// pose task on the right sole while its contact rows hold it (the single-leg lift-off tick)
/// leaves q̈_cmd unchanged — its projected J M⁻¹ Jᵀ is round-off only and must not be inverted
/// (task_projection.hpp). WBIC and WBLC (the same projection).
template <class C>
void redundantTaskCase(const char* name) {
  SCOPED_TRACE(name);
  ConfigVector q;
  TangentVector v;
  perturbedState(2, q, v);
  auto a = std::make_unique<C>(), b = std::make_unique<C>();
  configure(*a, q);
  configure(*b, q);
  auto d = std::make_unique<g1::Data<double>>();
  ConfigVector qn = q;
  qn.segment<4>(3).normalize();
  g1::update(*d, qn, v);
  auto& f = b->frames[1];
  f.enabled = true;
  f.frame = OpFrame::right_sole;
  f.mode = w::FrameTaskMode::kPose;
  f.weight_position = 100;
  f.weight_orientation = 100;
  f.p_ref = d->p_WF[OpFrame::right_sole] + Eigen::Vector3d(0, 0, 0.05);  // asks for a lift
  f.R_ref = d->R_WF[OpFrame::right_sole];
  ASSERT_EQ(a->tick(q, v).status, ControllerStatus::kOk);
  ASSERT_EQ(b->tick(q, v).status, ControllerStatus::kOk) << w::toString(b->output().status);
  const auto& qa = a->policy().projection.qdd;
  const auto& qb = b->policy().projection.qdd;
  EXPECT_LT((qa - qb).cwiseAbs().maxCoeff(), 1e-9 * (1 + qa.cwiseAbs().maxCoeff()));
  EXPECT_EQ(a->policy().projection.rank, b->policy().projection.rank);
}

TEST(G1Formulations, ProjectionDropsTasksInTheNullSpaceOfHigherOnes) {
  redundantTaskCase<CtrlI>("wbic");
  redundantTaskCase<CtrlL>("wblc");
}

TEST(G1Formulations, HierarchicalHigherLevelsIgnoreLowerLevels) {
  ConfigVector q;
  TangentVector v;
  perturbedState(3, q, v);
  auto a = std::make_unique<CtrlH>();
  auto b = std::make_unique<CtrlH>();
  configure(*a, q);
  configure(*b, q);
  for (int j = 0; j < kNj; ++j) b->posture.q_ref[j] += 0.3 * std::sin(2.0 * j);  // wild posture
  b->posture.kp.setConstant(400);
  ASSERT_EQ(a->tick(q, v).status, ControllerStatus::kOk);
  ASSERT_EQ(b->tick(q, v).status, ControllerStatus::kOk);
  const auto& ha = a->policy().hqp;
  const auto& hb = b->policy().hqp;
  // level 0 (dynamics, contacts) exact; level 3 (CoM, pelvis: 6 rows, feasible) achieved
  EXPECT_LT(ha.level_residual[0], 1e-9);
  EXPECT_LT(hb.level_residual[0], 1e-9);
  // Level 3 is "achieved" up to its O(ε) regularisation bias: the level QP minimises
  // ‖Ā u − b̄‖² + ε‖u‖² with ε = 1e-8·(1 + max diag ĀᵀĀ) (hierarchical_qp.hpp), so its residual
  // is ε (ĀĀᵀ + ε)⁻¹ b̄, a few 1e-7 of ‖b̄‖ here: bound it by 1e-6 ‖W½ b‖ (b̄ = W½ b at this level
  // up to the higher levels' x*, which does not move the CoM and pelvis rows much).
  const auto& Ra = a->rows;
  double wb = 0;
  for (int i = 0; i < 3; ++i) wb += Ra.com.weight[i] * Ra.com.b[i] * Ra.com.b[i];
  for (int i = 0; i < 3; ++i) wb += Ra.frame[0].weight[i] * Ra.frame[0].b[i] * Ra.frame[0].b[i];
  EXPECT_LT(ha.level_residual[3], 1e-6 * std::sqrt(wb)) << std::sqrt(wb);
  // whatever the posture asks, levels 0–3 are the same problems: bitwise the same residual, and
  // the same CoM acceleration
  EXPECT_EQ(ha.level_residual[3], hb.level_residual[3]);
  const Eigen::Vector3d cdd_a = Ra.com.A_v * a->output().vdot, cdd_b = Ra.com.A_v * b->output().vdot;
  EXPECT_LT((cdd_a - cdd_b).cwiseAbs().maxCoeff(), 1e-9);
  // …while the posture levels differ
  EXPECT_GT((a->output().vdot - b->output().vdot).norm(), 1.0);
  EXPECT_GT(hb.level_residual[4], ha.level_residual[4]);
}

TEST(G1Formulations, HierarchicalLowerLevelIsOptimalInTheNullSpace) {
  ConfigVector q;
  TangentVector v;
  perturbedState(4, q, v);
  auto c = std::make_unique<CtrlH>();
  configure(*c, q);
  c->policy().hqp.record_level = 4;  // the posture level
  ASSERT_EQ(c->tick(q, v).status, ControllerStatus::kOk);
  const auto& h = c->policy().hqp;
  ASSERT_TRUE(h.level_qp[4]);
  const auto& P = h.recorded_problem;
  const auto& Rz = h.recorded_result;
  ASSERT_EQ(Rz.status, keel::qp::Status::kOptimal);
  // KKT in long double: H z + g + Cᵀ y + y_bnd = 0, l ≤ C z ≤ u, signs and complementarity.
  using LD = long double;
  const int n = P.n;
  ASSERT_GT(n, 0);
  LD stat = 0, scale = 1;
  for (int i = 0; i < n; ++i) {
    LD s = P.g[i];
    for (int j = 0; j < n; ++j) s += LD(i >= j ? P.H(i, j) : P.H(j, i)) * LD(Rz.z[j]);
    for (int r = 0; r < P.n_in; ++r) s += LD(P.C(r, i)) * LD(Rz.y_in[r]);
    s += LD(Rz.y_bnd[i]);
    stat = std::max(stat, std::abs(s));
    scale = std::max(scale, std::abs(LD(P.g[i])));
  }
  EXPECT_LT(double(stat / scale), 1e-9);
  int active = 0;
  for (int r = 0; r < P.n_in; ++r) {
    LD cz = 0;
    for (int j = 0; j < n; ++j) cz += LD(P.C(r, j)) * LD(Rz.z[j]);
    EXPECT_GE(double(cz - P.l[r]), -1e-8) << r;
    EXPECT_LE(double(cz - P.u[r]), 1e-8) << r;
    if (Rz.y_in[r] > 0) EXPECT_NEAR(double(cz - P.u[r]), 0.0, 1e-8) << r;
    if (Rz.y_in[r] < 0) EXPECT_NEAR(double(cz - P.l[r]), 0.0, 1e-8) << r;
    active += Rz.y_in[r] != 0 ? 1 : 0;
  }
  // Independent: the null space of the level-0 and level-3 equality rows (FullPivLU kernel of the
  // stacked rows), and the gradient of the posture objective there. With no active inequality the
  // projected gradient is only the O(ε) regularisation.
  const auto& R = c->rows;
  constexpr int kNx = kNv + 24;
  Eigen::Matrix<double, 24, kNx> E = Eigen::Matrix<double, 24, kNx>::Zero();
  E.block<6, kNv>(0, 0) = R.dynamics.A_v;
  E.block<6, 24>(0, kNv) = R.dynamics.A_f;
  E.block<12, kNv>(6, 0) = R.no_slip.A_v;
  E.block<12, 24>(6, kNv) = R.no_slip.A_f;
  E.block<3, kNv>(18, 0) = R.com.A_v;
  E.block<3, kNv>(21, 0) = R.frame[0].A_v.topRows<3>();
  Eigen::FullPivLU<Eigen::Matrix<double, 24, kNx>> lu(E);
  const Eigen::MatrixXd N = lu.kernel();  // test code: dynamic sizes are fine here
  EXPECT_EQ(N.cols(), kNx - 24);
  Eigen::Matrix<double, kNx, 1> x;
  x << c->output().vdot, c->output().f;
  Eigen::Matrix<double, kNj, kNx> Ap = Eigen::Matrix<double, kNj, kNx>::Zero();
  Ap.block<kNj, kNv>(0, 0) = R.posture.A_v;
  const Eigen::Matrix<double, kNj, 1> res = Ap * x - R.posture.b;
  const Eigen::VectorXd grad = N.transpose() * (Ap.transpose() * R.posture.weight.asDiagonal() * res);
  const double gscale = (N.transpose() * Ap.transpose() * R.posture.weight.asDiagonal() * R.posture.b).norm();
  if (active == 0) EXPECT_LT(grad.norm(), 1e-6 * (1 + gscale)) << grad.norm() << " " << gscale;
  // and the higher rows hold: level 0 exactly (the no-slip rows with the contact damping)
  const Eigen::Matrix<double, 12, 1> xdd_c = R.no_slip.lower - c->policy().contact_kd * (R.no_slip.A_v * v);
  EXPECT_LT((E.topRows<18>() * x - (Eigen::Matrix<double, 18, 1>() << R.dynamics.lower, xdd_c).finished())
                .cwiseAbs().maxCoeff(), 1e-9);
}

/// Contact damping (task_stack.hpp): from a state whose soles move (the contact-consistent
/// perturbed state plus a sinking, rolling base), the prioritised formulations command the sole
/// accelerations ẍ_c = J v̇ + J̇ v = −K_d J v (6-D, each foot; J, J̇v of the sole frames from the
/// generated model, not the rows): exactly for HQP (level 0) and WBIC's projection, and as the
/// target of WBLC's contact cost (its relaxation trades it: only the decay is checked there).
/// With contact_kd = 0 the HQP gives ẍ_c = 0 (the rows' own target).
template <class C>
Eigen::Matrix<double, 12, 1> soleAccelerationError(C& c, double kd, const TangentVector* vdot_used) {
  ConfigVector q;
  TangentVector v;
  perturbedState(3, q, v);
  configure(c, q);
  v[2] -= 0.02;  // base sinking [m/s] (base frame ≈ world here) and rolling [rad/s]
  v[3] += 0.05;
  q.segment<4>(3).normalize();
  auto d = std::make_unique<g1::Data<double>>();
  g1::update(*d, q, v);
  const auto& out = c.tick(q, v);
  EXPECT_EQ(out.status, ControllerStatus::kOk) << w::toString(out.status);
  const TangentVector& vd = *vdot_used;  // read after the tick
  Eigen::Matrix<double, 12, 1> e;
  const int soles[2] = {OpFrame::left_sole, OpFrame::right_sole};
  for (int g = 0; g < 2; ++g) {
    const auto& J = d->J[soles[g]];
    const Eigen::Matrix<double, 6, 1> xd = J * v;
    EXPECT_GT(xd.norm(), 0.01) << g;  // the soles move
    e.segment<6>(6 * g) = J * vd + d->Jdot_v[soles[g]] + kd * xd;
  }
  return e;
}

TEST(G1Formulations, ContactDamping) {
  {
    auto c = std::make_unique<CtrlH>();
    const TangentVector* vd = &c->output().vdot;
    const double kd = c->policy().contact_kd;
    EXPECT_GT(kd, 0.0);
    EXPECT_LT(soleAccelerationError(*c, kd, vd).cwiseAbs().maxCoeff(), 1e-8);
  }
  {
    auto c = std::make_unique<CtrlH>();
    c->policy().contact_kd = 0;
    const TangentVector* vd = &c->output().vdot;
    EXPECT_LT(soleAccelerationError(*c, 0.0, vd).cwiseAbs().maxCoeff(), 1e-8);
  }
  {
    auto c = std::make_unique<CtrlI>();
    const TangentVector* vd = &c->policy().projection.qdd;
    EXPECT_LT(soleAccelerationError(*c, c->policy().contact_kd, vd).cwiseAbs().maxCoeff(), 1e-8);
  }
  {
    auto c = std::make_unique<CtrlL>();
    const TangentVector* vd = &c->policy().projection.qdd;
    EXPECT_LT(soleAccelerationError(*c, c->policy().contact_kd, vd).cwiseAbs().maxCoeff(), 1e-8);
    // the relaxed command: the sole accelerations oppose the sole velocities
    ConfigVector q;
    TangentVector v;
    perturbedState(3, q, v);
    v[2] -= 0.02;
    v[3] += 0.05;
    q.segment<4>(3).normalize();
    auto d = std::make_unique<g1::Data<double>>();
    g1::update(*d, q, v);
    const int soles[2] = {OpFrame::left_sole, OpFrame::right_sole};
    for (int g = 0; g < 2; ++g) {
      const Eigen::Matrix<double, 6, 1> xd = d->J[soles[g]] * v;
      const Eigen::Matrix<double, 6, 1> a = d->J[soles[g]] * c->output().vdot + d->Jdot_v[soles[g]];
      EXPECT_LT(a.dot(xd), -0.5 * c->policy().contact_kd * xd.squaredNorm()) << g;
    }
  }
}

TEST(G1Formulations, WeightedPolicyEqualsDirectAssembly) {
  // The controller's weighted path (policy interface) against WeightedFormulation + Solver called
  // directly on the same rows: bitwise equal solutions.
  auto c = std::make_unique<CtrlW>();
  ConfigVector q;
  TangentVector v;
  perturbedState(5, q, v);
  configure(*c, q);
  ASSERT_EQ(c->tick(q, v).status, ControllerStatus::kOk);
  // 18 equalities; 40 friction + 29 torque + 8 CoP + 29 joint-limit inequalities at most
  using F = w::WeightedFormulation<double, kNv, 8, w::DirectForce, 18, 106>;
  auto f = std::make_unique<F>();
  auto P = std::make_unique<F::Problem>();
  auto res = std::make_unique<keel::qp::Result<double, F::kNz, 18, 106>>();
  auto solver = std::make_unique<QpSolver<double, F::kNz, 18, 106>>();
  const auto& R = c->rows;
  f->begin(*P);
  f->addTask(R.com, *P);
  f->addTask(R.frame[0], *P);
  f->addTask(R.posture, *P);
  f->addRegularisation(1e-4, 1e-4, *P);
  f->addEquality(R.dynamics, *P);
  f->addEquality(R.no_slip, *P);
  f->addInequality(R.friction, *P);
  f->addInequality(R.torque, *P);
  f->addInequality(R.cop, *P);
  f->addInequality(R.joint_limits, *P);
  f->finish(*P);
  // The controller's own QP settings (range-space cold search, Controller::qp_settings): the same
  // QP with the same settings gives bitwise the same answer. (With the library's default, the
  // J-form search, the answer differs by rounding, 4e-15 here.)
  ASSERT_EQ(solver->solve(*P, c->qp_settings, *res), keel::qp::Status::kOptimal);
  for (int i = 0; i < F::kNz; ++i) EXPECT_EQ(res->z[i], c->formulation.result.z[i]) << i;
  EXPECT_EQ(0.0, (c->output().vdot - res->z.head<kNv>()).cwiseAbs().maxCoeff());
}

// --- the controller's newer inputs, honoured by every formulation that can --------------------

/// The left elbow 5 mm below its upper limit moving towards it at 0.3 rad/s, the posture task
/// pulling it through: the joint-limit row (2/h²)(q_hi − q − q̇ h) = −8.4 rad/s² (computed here
/// from the formula, constraints/joint_limits.hpp) bounds v̇ of the elbow in the hierarchical QP
/// (level 2), WBLC (δq̈) and the momentum-based QP; without the rows the elbow accelerates out.
template <class C>
void jointLimitCase() {
  ConfigVector q = nominalStance();
  const int j = 18;  // left elbow
  const double hi = g1::kPosUpper[j];
  q[7 + j] = hi - 0.005;
  TangentVector v = TangentVector::Zero();
  v[6 + j] = 0.3;  // an arm joint: the feet stay at rest
  auto c = std::make_unique<C>();
  configure(*c, q);
  c->posture.q_ref[j] = hi + 0.5;
  c->posture.weight[j] = 100;
  const auto& out = c->tick(q, v);
  ASSERT_EQ(out.status, ControllerStatus::kOk) << w::toString(out.status);
  const double h = c->joint_limits.horizon;
  const double upper = 2 / (h * h) * (0.005 - 0.3 * h);
  EXPECT_LE(out.vdot[6 + j], upper + 1e-7);
  EXPECT_GT(out.vdot[6 + j], upper - 1.0);  // and the posture task still pushes it to the bound
  EXPECT_LT(dynamicsResidual(*c, q, v), 1e-8);
  c->joint_limits.enabled = false;
  EXPECT_GT(c->tick(q, v).vdot[6 + j], 0.0);
}

TEST(G1Formulations, JointLimitRowsBoundTheJointAcceleration) {
  jointLimitCase<CtrlH>();
  jointLimitCase<CtrlL>();
  jointLimitCase<CtrlM>();
}

/// The right foot on two of its sole points (4 and 5 down, 6 and 7 detached, as the contact
/// estimator leaves a rolled foot; the 5 pivot rows, constraints/contact_no_slip.hpp), at rest:
/// every formulation gives zero force on the detached points, the full dynamics through RNEA, and
/// the points in contact keep zero acceleration where the formulation holds the contacts as
/// equalities (weighted, HQP level 0, momentum-based; WBIC and WBLC relax them by design).
template <class C>
void edgeContactCase(const char* name, double contact_tol) {
  SCOPED_TRACE(name);
  const ConfigVector q = nominalStance();
  const TangentVector v = TangentVector::Zero();
  auto c = std::make_unique<C>();
  configure(*c, q);
  c->contacts.contact[6].setInContact(false);
  c->contacts.contact[7].setInContact(false);
  const auto& out = c->tick(q, v);
  ASSERT_EQ(out.status, ControllerStatus::kOk) << w::toString(out.status);
  EXPECT_EQ(c->no_slip.group_rows[1], 5);
  EXPECT_FALSE(out.torque_clamped);
  EXPECT_LT(dynamicsResidual(*c, q, v), 1e-8);
  auto d = std::make_unique<g1::Data<double>>();
  g1::update(*d, q, v);
  double fz_edge = 0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d f = out.f.template segment<3>(3 * k);
    if (k >= 6) {
      EXPECT_LT(f.norm(), 1e-8) << k;
      continue;
    }
    EXPECT_GE(f.z(), -1e-7) << k;
    if (k >= 4) fz_edge += f.z();
    const int fr = OpFrame::left_contact_0 + k;
    const Eigen::Vector3d acc = d->J[fr].topRows<3>() * out.vdot + d->Jdot_v[fr].head<3>();
    if (contact_tol > 0) EXPECT_LT(acc.cwiseAbs().maxCoeff(), contact_tol) << k;
  }
  EXPECT_GT(fz_edge, 1.0);  // the edge carries load
}

TEST(G1Formulations, EdgeContactRows) {
  edgeContactCase<CtrlW>("weighted", 1e-8);
  edgeContactCase<CtrlH>("hqp", 1e-8);
  edgeContactCase<CtrlI>("wbic", 0);  // WBIC's δ_f moves the base: the contacts are not held exactly
  edgeContactCase<CtrlL>("wblc", 0);  // WBLC: contact accelerations are a cost (weight_contact)
  edgeContactCase<CtrlM>("momentum", 1e-8);
}

/// Points whose force is held at zero — heel points out of contact in a flat-on-edge foot, a
/// lifted foot (zero-wrench rows), a foot at the first tick of its touch-down ramp (cap 0) —
/// carry exactly 0 N in every formulation, and their force columns are zero in the rows that
/// couple forces to the motion (wbc/constraints/held_forces.hpp). With those columns in, the QP
/// returned them as rounding noise −D⁻¹A_fᵀμ (≈ 1e-12 N in double, 6e-2 N in float). The full
/// dynamics through RNEA still hold (the held forces multiply zero Jacobian columns nowhere).
enum class Held { kEdge, kLifted, kTouchDown };
/// exact = false: |f| ≤ 1e-9 N instead of bitwise 0 (HQP with a lifted foot: its level 0 solves
/// the equalities, the zero-wrench rows among them, as a min-norm least-squares problem through a
/// Householder QR of all 59 columns, which mixes the held forces with the others at rounding level).
template <class C>
void heldForcesCase(const char* name, Held how, bool exact = true) {
  SCOPED_TRACE(name);
  SCOPED_TRACE(static_cast<int>(how));
  const ConfigVector q = nominalStance();
  const TangentVector v = TangentVector::Zero();
  auto c = std::make_unique<C>();
  configure(*c, q);
  c->com.c_ref.y() += 0.03;  // towards the left foot (the one that stays)
  bool held_expected[8] = {};
  if (how == Held::kEdge) {
    c->contacts.contact[6].setInContact(false);
    c->contacts.contact[7].setInContact(false);
    held_expected[6] = held_expected[7] = true;
  } else {
    c->contacts.setGroupInContact(1, false);
    if (how == Held::kTouchDown) c->contacts.touchDownGroup(1);  // in contact, cap ramping from 0
    for (int k = 4; k < 8; ++k) held_expected[k] = true;
  }
  for (int k = 0; k < 8; ++k) ASSERT_EQ(c->contacts.forceHeldAtZero(k), held_expected[k]) << k;
  if (how == Held::kTouchDown)
    for (int k = 4; k < 8; ++k) ASSERT_TRUE(c->contacts.contact[k].inContact()) << k;
  const auto& out = c->tick(q, v);
  ASSERT_EQ(out.status, ControllerStatus::kOk) << w::toString(out.status) << " qp "
                                               << keel::qp::toString(out.qp_status);
  double fz_standing = 0;
  for (int k = 0; k < 8; ++k) {
    const auto dyn = c->rows.dynamics.A_f.template middleCols<3>(3 * k);
    const auto trq = c->rows.torque.A_f.template middleCols<3>(3 * k);
    if (held_expected[k]) {
      for (int e = 0; e < 3; ++e) {
        if (exact)
          EXPECT_EQ(out.f[3 * k + e], 0.0) << "point " << k << " component " << e;
        else
          EXPECT_LE(std::abs(out.f[3 * k + e]), 1e-9) << "point " << k << " component " << e;
      }
      EXPECT_EQ(dyn.topRows(6).cwiseAbs().maxCoeff(), 0.0) << k;
      EXPECT_EQ(trq.topRows(c->rows.torque.rows).cwiseAbs().maxCoeff(), 0.0) << k;
    } else {
      EXPECT_GT(dyn.topRows(6).cwiseAbs().maxCoeff(), 0.5) << k;  // −J_cᵀ: unit entries at least
      fz_standing += out.f[3 * k + 2];
    }
  }
  // the standing points carry the robot (Σ f_z = m (g + c̈_z); c̈_z ≈ −1 m/s² from the CoM task)
  EXPECT_GT(fz_standing, 0.5 * G1Robot::kTotalMass * 9.81);
  EXPECT_LT(dynamicsResidual(*c, q, v), 1e-8);
}

TEST(G1Formulations, HeldPointsCarryExactlyZeroForce) {
  for (Held how : {Held::kEdge, Held::kLifted, Held::kTouchDown}) {
    heldForcesCase<CtrlW>("weighted", how);
    heldForcesCase<CtrlH>("hqp", how, how != Held::kLifted);
    heldForcesCase<CtrlI>("wbic", how);
    heldForcesCase<CtrlL>("wblc", how);
    heldForcesCase<CtrlM>("momentum", how);
  }
}

/// A run-time torque scale s = 0.25 (torque_limits.scale): every formulation's τ is within
/// s·τ_max — through its torque rows (weighted, HQP, WBLC) or the controller's clamp (WBIC,
/// momentum-based: clamped and reported) — and an invalid s (1.5) falls back with kBadLimits.
template <class C>
void torqueScaleCase() {
  ConfigVector q;
  TangentVector v;
  perturbedState(1, q, v);
  auto c = std::make_unique<C>();
  configure(*c, q);
  c->torque_limits.scale = 0.25;
  const auto& out = c->tick(q, v);
  ASSERT_EQ(out.status, ControllerStatus::kOk) << w::toString(out.status);
  EXPECT_EQ(out.torque_limit_scale, 0.25);
  for (int j = 0; j < kNj; ++j) EXPECT_LE(std::abs(out.tau[j]), 0.25 * g1::kEffortLimit[j] + 1e-6) << j;
  c->torque_limits.scale = 1.5;
  const auto& bad = c->tick(q, v);
  EXPECT_EQ(bad.status, ControllerStatus::kBadLimits);
  EXPECT_TRUE(bad.fallback);
  for (int j = 0; j < kNj; ++j) EXPECT_LE(std::abs(bad.tau[j]), 0.25 * g1::kEffortLimit[j] + 1e-12) << j;
}

TEST(G1Formulations, TorqueScaleAndBadLimits) {
  torqueScaleCase<CtrlW>();
  torqueScaleCase<CtrlH>();
  torqueScaleCase<CtrlI>();
  torqueScaleCase<CtrlL>();
  torqueScaleCase<CtrlM>();
}

template <class C>
void checkFallback(C& c, const ConfigVector& q) {
  // f_min = 2000 N per point (8 rows violated at the unconstrained optimum) with an iteration cap
  // of 1 and a cold start: every formulation's QP stops at the cap (WBIC, the momentum-based QP
  // and the slack level of the HQP stay feasible with such an f_min — δ_f, q̈ or the slacks absorb
  // it — so the cap is what fails them), the tick reports kQpFailed and the torques follow the
  // documented fallback law τ = α τ_last (v = 0: no damping term).
  const TangentVector v = TangentVector::Zero();
  ASSERT_EQ(c.tick(q, v).status, ControllerStatus::kOk);
  const Eigen::Matrix<double, kNj, 1> tau0 = c.output().tau;
  for (int k = 0; k < 8; ++k) c.contacts.contact[k].params.f_min = 2000;
  c.qp_settings.max_iter = 1;
  c.qp_settings.warm_start = false;
  const auto& out = c.tick(q, v);
  EXPECT_EQ(out.status, ControllerStatus::kQpFailed) << keel::qp::toString(out.qp_status);
  EXPECT_EQ(out.qp_status, keel::qp::Status::kIterationLimit);
  EXPECT_TRUE(out.fallback);
  const double alpha = std::exp(-c.dt / c.fallback_decay_time);
  for (int j = 0; j < kNj; ++j) EXPECT_NEAR(out.tau[j], alpha * tau0[j], 1e-12);
}

template <class C>
void fallbackCase() {
  const ConfigVector q = nominalStance();
  auto c = std::make_unique<C>();
  configure(*c, q);
  checkFallback(*c, q);
}

TEST(G1Formulations, IterationCapGivesFallback) {
  fallbackCase<CtrlH>();
  fallbackCase<CtrlI>();
  fallbackCase<CtrlL>();
  fallbackCase<CtrlM>();
}

}  // namespace
