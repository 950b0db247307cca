// Simbody reference quantities in Keel's convention; the formulas are in simbody_reference.hpp.
#include "keel_simbody/simbody_reference.hpp"

#include <stdexcept>
#include <utility>

namespace keel::simbody {

using SimTK::MobilizedBody;
using SimTK::SpatialVec;
using SimTK::Vec3;

namespace {

/// P6: a Simbody [ω; v] block (6 × n) into Keel's [v; ω].
MatX swapAngLin(const MatX& J6) {
  MatX out(J6.rows(), J6.cols());
  out.topRows(3) = J6.bottomRows(3);
  out.bottomRows(3) = J6.topRows(3);
  return out;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& x) {
  Eigen::Matrix3d S;
  S << 0, -x.z(), x.y(), x.z(), 0, -x.x(), -x.y(), x.x(), 0;
  return S;
}

}  // namespace

SimbodyReference::SimbodyReference(const UrdfSimbodyModel& model, std::vector<FrameDef> frames,
                                   VecX armature)
    : model_(model), frames_(std::move(frames)), armature_(std::move(armature)) {
  if (armature_.size() == 0) armature_ = VecX::Zero(model_.nj());
  if (armature_.size() != model_.nj()) throw std::runtime_error("armature has the wrong size");
  state_ = model_.defaultState();
  for (const FrameDef& f : frames_) {
    frame_bodies_.push_back(model_.link(f.link).mobod);
    frame_stations_.push_back(toSimTK(f.p_LF_L));
  }
  for (const LinkBody& l : model_.links()) {
    com_bodies_.push_back(l.mobod);
    com_stations_.push_back(l.com_L);
  }
}

SimTK::Vector_<SpatialVec> SimbodyReference::gravityBodyForces(const SimTK::State& s) const {
  return simbody::gravityBodyForces(model_, s);
}

SimTK::Vector_<SpatialVec> gravityBodyForces(const UrdfSimbodyModel& model, const SimTK::State& s) {
  const SimTK::SimbodyMatterSubsystem& matter = model.matter();
  SimTK::Vector_<SpatialVec> F(matter.getNumBodies());
  F.setToZero();
  for (const LinkBody& l : model.links()) {
    const MobilizedBody& b = matter.getMobilizedBody(l.mobod);
    const Vec3 f(0, 0, -9.81 * l.mass);
    const Vec3 r_W = b.getBodyRotation(s) * l.com_L;  // body origin -> CoM, in Ground
    F[l.mobod] += SpatialVec(r_W % f, f);             // torque about the origin; force
  }
  return F;
}

void SimbodyReference::compute(const VecX& q, const VecX& v, Reference* out) {
  const SimTK::SimbodyMatterSubsystem& matter = model_.matter();
  const int nv = model_.nv();
  const int nj = model_.nj();
  const int jo = model_.floatingBase() ? 6 : 0;
  setKeelState(model_, state_, q, v);
  const SimTK::State& s = state_;
  const MatX T = keelToSimbodyVelocityMap(model_, s);
  const VecX Tdv = keelToSimbodyVelocityBias(model_, s);
  const SimTK::Vector_<SpatialVec> Fg = gravityBodyForces(s);
  const SimTK::Vector noMobilityForces;

  // M.
  SimTK::Matrix Ms;
  matter.calcM(s, Ms);
  const MatX MS = toEigen(Ms);
  out->M = T.transpose() * MS * T;
  for (int j = 0; j < nj; ++j) out->M(jo + j, jo + j) += armature_[j];

  // h = Tᵀ (M_S Ṫv + C_S u − F_grav).
  SimTK::Vector r;
  matter.calcResidualForceIgnoringConstraints(s, noMobilityForces, Fg, toSimTK(Tdv), r);
  out->h = T.transpose() * toEigen(r);

  // g at u = 0 (velocities do not change the position-stage gravity forces).
  {
    SimTK::State s0 = s;
    s0.updU() = 0;
    model_.system().realize(s0, SimTK::Stage::Velocity);
    matter.calcResidualForceIgnoringConstraints(s0, noMobilityForces, Fg, SimTK::Vector(), r);
    out->g = T.transpose() * toEigen(r);
  }

  // Link placements.
  const size_t nl = model_.links().size();
  out->R_WL.resize(nl);
  out->p_WL.resize(nl);
  for (size_t i = 0; i < nl; ++i) {
    const SimTK::Transform& X = matter.getMobilizedBody(model_.links()[i].mobod).getBodyTransform(s);
    out->R_WL[i] = toEigen(X.R());
    out->p_WL[i] = toEigen(X.p());
  }

  // Operational frames.
  const size_t nf = frames_.size();
  out->R_WF.resize(nf);
  out->p_WF.resize(nf);
  out->J.resize(nf);
  out->Jdot_v.resize(nf);
  if (nf > 0) {
    SimTK::Matrix JF;
    matter.calcFrameJacobian(s, frame_bodies_, frame_stations_, JF);  // 6 nf × nu, [ω; v] per frame
    SimTK::Vector_<SpatialVec> JFdu;
    matter.calcBiasForFrameJacobian(s, frame_bodies_, frame_stations_, JFdu);
    const MatX JFe = toEigen(JF);
    for (size_t f = 0; f < nf; ++f) {
      const SimTK::Transform& X_WL = matter.getMobilizedBody(frame_bodies_[f]).getBodyTransform(s);
      const Eigen::Matrix3d R_WL = toEigen(X_WL.R());
      out->R_WF[f] = R_WL * frames_[f].R_LF;
      out->p_WF[f] = toEigen(X_WL.p()) + R_WL * frames_[f].p_LF_L;
      const MatX JS = JFe.middleRows(6 * static_cast<int>(f), 6);
      out->J[f] = swapAngLin(JS * T);
      Vec6 biasS;
      biasS << toEigen(JFdu[f][0]), toEigen(JFdu[f][1]);
      const Vec6 b = biasS + JS * Tdv;
      out->Jdot_v[f] << b.tail<3>(), b.head<3>();
    }
  }

  // CoM, J_com, J̇_com v, A, Ȧv from the frame Jacobians and biases at every body's CoM.
  SimTK::Matrix JC;
  matter.calcFrameJacobian(s, com_bodies_, com_stations_, JC);
  SimTK::Vector_<SpatialVec> JCdu;
  matter.calcBiasForFrameJacobian(s, com_bodies_, com_stations_, JCdu);
  const MatX JCe = toEigen(JC);
  const VecX u = toEigen(s.getU());
  const double mtot = model_.totalMass();
  const Eigen::Vector3d c = toEigen(matter.calcSystemMassCenterLocationInGround(s));
  out->com = c;
  MatX JcomS = MatX::Zero(3, s.getNU());
  MatX AS = MatX::Zero(6, s.getNU());
  Eigen::Vector3d JcomdvS = Eigen::Vector3d::Zero();
  Vec6 AdvS = Vec6::Zero();
  for (size_t i = 0; i < model_.links().size(); ++i) {
    const LinkBody& l = model_.links()[i];
    if (l.mass == 0.0) continue;
    const MobilizedBody& b = matter.getMobilizedBody(l.mobod);
    const SimTK::Transform& X = b.getBodyTransform(s);
    const Eigen::Matrix3d R = toEigen(X.R());
    // Inertia about the body's CoM, in Ground axes.
    const SimTK::Inertia Ic_B = b.getBodyMassProperties(s).calcCentralInertia();
    const Eigen::Matrix3d Ic_W = R * toEigen(Ic_B.toMat33()) * R.transpose();
    const Eigen::Vector3d p_c = toEigen(X.p()) + R * toEigen(l.com_L);
    const Eigen::Vector3d d = p_c - c;
    const MatX Jw = JCe.middleRows(6 * static_cast<int>(i), 3);
    const MatX Jv = JCe.middleRows(6 * static_cast<int>(i) + 3, 3);
    const Eigen::Vector3d bw = toEigen(JCdu[i][0]), bv = toEigen(JCdu[i][1]);
    const Eigen::Vector3d w = Jw * u;
    JcomS += l.mass * Jv;
    JcomdvS += l.mass * bv;
    AS.topRows(3) += l.mass * Jv;
    AS.bottomRows(3) += Ic_W * Jw + l.mass * skew(d) * Jv;
    AdvS.head<3>() += l.mass * bv;
    AdvS.tail<3>() += l.mass * d.cross(bv) + Ic_W * bw + w.cross(Ic_W * w);
  }
  JcomS /= mtot;
  JcomdvS /= mtot;
  out->Jcom = JcomS * T;
  out->Jcom_dot_v = JcomdvS + JcomS * Tdv;
  out->Ag = AS * T;
  out->Ag_dot_v = AdvS + AS * Tdv;
  const SpatialVec hS = matter.calcSystemCentralMomentum(s);
  out->hg_simbody << toEigen(hS[1]), toEigen(hS[0]);
  (void)nv;
}

VecX SimbodyReference::rnea(const VecX& q, const VecX& v, const VecX& a) {
  setKeelState(model_, state_, q, v);
  const SimTK::State& s = state_;
  const MatX T = keelToSimbodyVelocityMap(model_, s);
  const VecX udot = T * a + keelToSimbodyVelocityBias(model_, s);
  SimTK::Vector r;
  model_.matter().calcResidualForceIgnoringConstraints(s, SimTK::Vector(), gravityBodyForces(s),
                                                       toSimTK(udot), r);
  VecX tau = T.transpose() * toEigen(r);
  const int jo = model_.floatingBase() ? 6 : 0;
  for (int j = 0; j < model_.nj(); ++j) tau[jo + j] += armature_[j] * a[jo + j];
  return tau;
}

}  // namespace keel::simbody
