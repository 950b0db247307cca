// Keel <-> Simbody state conversions; the math is in keel_state_map.hpp.
#include "keel_simbody/keel_state_map.hpp"

#include <cmath>
#include <stdexcept>

namespace keel::simbody {

using SimTK::State;

Eigen::Matrix3d toEigen(const SimTK::Mat33& R) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = R(r, c);
  return out;
}

VecX toEigen(const SimTK::Vector& x) {
  VecX out(x.size());
  for (int i = 0; i < x.size(); ++i) out[i] = x[i];
  return out;
}

MatX toEigen(const SimTK::Matrix& x) {
  MatX out(x.nrow(), x.ncol());
  for (int r = 0; r < x.nrow(); ++r)
    for (int c = 0; c < x.ncol(); ++c) out(r, c) = x(r, c);
  return out;
}

SimTK::Vector toSimTK(const VecX& x) {
  SimTK::Vector out(static_cast<int>(x.size()));
  for (int i = 0; i < x.size(); ++i) out[i] = x[i];
  return out;
}

static void checkSizes(const UrdfSimbodyModel& model, const VecX& q, const VecX& v) {
  if (q.size() != model.nq() || v.size() != model.nv())
    throw std::runtime_error("setKeelState: q/v have the wrong size");
}

void setKeelState(const UrdfSimbodyModel& model, State& s, const VecX& q, const VecX& v) {
  checkSizes(model, q, v);
  const int off = model.floatingBase() ? 7 : 0;
  const int voff = model.floatingBase() ? 6 : 0;
  SimTK::Vector& sq = s.updQ();
  Eigen::Quaterniond quat;
  if (model.floatingBase()) {
    // Keel x,y,z,w  ->  Simbody w,x,y,z, then the position.
    // Copied as given (no renormalisation, so that q -> Simbody -> q is exact); Keel states
    // carry unit quaternions and we refuse anything else.
    quat = Eigen::Quaterniond(q[6], q[3], q[4], q[5]);
    if (std::abs(quat.norm() - 1.0) > 1e-12)
      throw std::runtime_error("setKeelState: the base quaternion is not unit");
    const int b = model.baseQIndex();
    sq[b + 0] = quat.w();
    sq[b + 1] = quat.x();
    sq[b + 2] = quat.y();
    sq[b + 3] = quat.z();
    for (int k = 0; k < 3; ++k) sq[b + 4 + k] = q[k];
  }
  for (int j = 0; j < model.nj(); ++j) sq[model.simbodyQIndexOfJoint(j)] = q[off + j];
  SimTK::Vector& su = s.updU();
  if (model.floatingBase()) {
    const Eigen::Matrix3d R = quat.toRotationMatrix();
    const Eigen::Vector3d w_W = R * v.segment<3>(3);
    const Eigen::Vector3d v_W = R * v.segment<3>(0);
    const int b = model.baseUIndex();
    for (int k = 0; k < 3; ++k) {
      su[b + k] = w_W[k];
      su[b + 3 + k] = v_W[k];
    }
  }
  for (int j = 0; j < model.nj(); ++j) su[model.simbodyUIndexOfJoint(j)] = v[voff + j];
  model.system().realize(s, SimTK::Stage::Velocity);
}

void getKeelState(const UrdfSimbodyModel& model, const State& s, VecX* q, VecX* v) {
  q->resize(model.nq());
  v->resize(model.nv());
  const int off = model.floatingBase() ? 7 : 0;
  const int voff = model.floatingBase() ? 6 : 0;
  const SimTK::Vector& sq = s.getQ();
  if (model.floatingBase()) {
    const int b = model.baseQIndex();
    (*q)[3] = sq[b + 1];
    (*q)[4] = sq[b + 2];
    (*q)[5] = sq[b + 3];
    (*q)[6] = sq[b + 0];
    for (int k = 0; k < 3; ++k) (*q)[k] = sq[b + 4 + k];
  }
  for (int j = 0; j < model.nj(); ++j) (*q)[off + j] = sq[model.simbodyQIndexOfJoint(j)];
  const SimTK::Vector& su = s.getU();
  if (model.floatingBase()) {
    // R from the stored quaternion (not from the cache) so that this works at any stage.
    const Eigen::Quaterniond quat((*q)[6], (*q)[3], (*q)[4], (*q)[5]);
    const Eigen::Matrix3d R = quat.normalized().toRotationMatrix();
    const int b = model.baseUIndex();
    const Eigen::Vector3d w_W(su[b], su[b + 1], su[b + 2]);
    const Eigen::Vector3d v_W(su[b + 3], su[b + 4], su[b + 5]);
    v->segment<3>(0) = R.transpose() * v_W;
    v->segment<3>(3) = R.transpose() * w_W;
  }
  for (int j = 0; j < model.nj(); ++j) (*v)[voff + j] = su[model.simbodyUIndexOfJoint(j)];
}

Eigen::Matrix3d baseRotation(const UrdfSimbodyModel& model, const State& s) {
  return toEigen(model.base().getBodyTransform(s).R());
}

MatX keelToSimbodyVelocityMap(const UrdfSimbodyModel& model, const State& s) {
  const int nu = s.getNU();
  MatX T = MatX::Zero(nu, model.nv());
  int voff = 0;
  if (model.floatingBase()) {
    const Eigen::Matrix3d R = baseRotation(model, s);
    const int b = model.baseUIndex();
    T.block<3, 3>(b, 3) = R;      // ω_W = R ω_B
    T.block<3, 3>(b + 3, 0) = R;  // v_W = R v_B
    voff = 6;
  }
  for (int j = 0; j < model.nj(); ++j) T(model.simbodyUIndexOfJoint(j), voff + j) = 1.0;
  return T;
}

VecX keelToSimbodyVelocityBias(const UrdfSimbodyModel& model, const State& s) {
  VecX Tdv = VecX::Zero(s.getNU());
  if (model.floatingBase()) {
    VecX q, v;
    getKeelState(model, s, &q, &v);
    const Eigen::Matrix3d R = baseRotation(model, s);
    const Eigen::Vector3d v_B = v.segment<3>(0), w_B = v.segment<3>(3);
    Tdv.segment<3>(model.baseUIndex() + 3) = R * w_B.cross(v_B);
  }
  return Tdv;
}

VecX keelToSimbodyAcceleration(const UrdfSimbodyModel& model, const State& s, const VecX& a) {
  return keelToSimbodyVelocityMap(model, s) * a + keelToSimbodyVelocityBias(model, s);
}

VecX simbodyToKeelAcceleration(const UrdfSimbodyModel& model, const State& s,
                               const SimTK::Vector& udot) {
  return keelToSimbodyVelocityMap(model, s).transpose() *
         (toEigen(udot) - keelToSimbodyVelocityBias(model, s));
}

}  // namespace keel::simbody
