// The G1's nominal standing configuration used by the tests, the simulation and the timing
// workloads (one definition; ../shared/qp/FORMAT.md §6.1 nominal joints).
#pragma once

#include <cmath>
#include <memory>

#include <Eigen/Core>
#include <Eigen/LU>

#include "g1_dynamics.hpp"
#include <keel/wbc/tasks/frame.hpp>

namespace keel::test {

using G1Config = Eigen::Matrix<double, keel::g1::kNq, 1>;

/// FORMAT.md §6.1 nominal joints (hip pitch −0.312, knee 0.669, ankle pitch −0.357, shoulder
/// pitch 0.2, shoulder roll ±0.2, elbow 0.6 [rad]), identity base orientation (quaternion x, y, z,
/// w), pelvis at z = 0.7567 m, not yet placed on the ground.
inline G1Config g1NominalJoints() {
  G1Config q = G1Config::Zero();
  q[2] = 0.7567;
  q[6] = 1.0;
  double* j = q.data() + 7;
  j[0] = j[6] = -0.312;   // hip pitch
  j[3] = j[9] = 0.669;    // knee
  j[4] = j[10] = -0.357;  // ankle pitch
  j[15] = j[22] = 0.2;    // shoulder pitch
  j[16] = 0.2;
  j[23] = -0.2;           // shoulder roll
  j[18] = j[25] = 0.6;    // elbow
  return q;
}

/// g1NominalJoints() with the pelvis lowered so that the mean height of the 8 sole points is
/// −penetration [m] (0: on the ground; the plant's spheres start loaded with 1.2e-3). d is left
/// updated at the unlowered configuration.
inline G1Config g1NominalStance(keel::g1::Data<double>& d, double penetration) {
  G1Config q = g1NominalJoints();
  keel::g1::update(d, q, Eigen::Matrix<double, keel::g1::kNv, 1>::Zero().eval());
  double z = 0;
  for (int c = 0; c < 8; ++c) z += d.p_WF[keel::g1::OpFrame::left_contact_0 + c].z();
  q[2] -= z / 8 + penetration;
  return q;
}

/// The same, with its own (heap) workspace: set-up code only.
inline G1Config g1NominalStance(double penetration) {
  auto d = std::make_unique<keel::g1::Data<double>>();
  return g1NominalStance(*d, penetration);
}

/// The stance set-up the G1 controller tests share: μ = 0.7 and f_min = 0 N at the 8 sole points,
/// the CoM task (weight 100) to the CoM at q plus dc [m, world], the pelvis orientation task
/// upright (weight 10; FORMAT.md §6.1), the posture at q's joints, regularisation 1e-4 on v̇ and
/// on f. C is any G1 controller type. Set-up code only (heap workspace).
template <class C>
void g1ConfigureStance(C& c, const G1Config& q, const Eigen::Vector3d& dc = Eigen::Vector3d::Zero()) {
  auto d = std::make_unique<keel::g1::Data<double>>();
  keel::g1::update(*d, q, Eigen::Matrix<double, keel::g1::kNv, 1>::Zero().eval());
  for (int k = 0; k < 8; ++k) {
    c.contacts.contact[k].params.mu = 0.7;
    c.contacts.contact[k].params.f_min = 0.0;
  }
  c.com.c_ref = d->com + dc;
  c.com.weight.setConstant(100);
  c.frames[0].enabled = true;
  c.frames[0].frame = keel::g1::OpFrame::pelvis;
  c.frames[0].mode = keel::wbc::FrameTaskMode::kOrientation;
  c.frames[0].weight_orientation = 10;
  c.posture.q_ref = q.template tail<keel::g1::kNj>();
  c.regularisation.weight_vdot = 1e-4;
  c.regularisation.weight_force = 1e-4;
}

/// Leg joint rates v(6:18) solved from J_sole v = 0 for both feet (12 equations, 12 leg joints),
/// the other entries of v kept, so the state is consistent with the contacts (FORMAT.md §6.3).
/// Set-up code only (heap workspace).
inline void g1ProjectOntoSoles(const G1Config& q, Eigen::Matrix<double, keel::g1::kNv, 1>& v) {
  using OpFrame = keel::g1::OpFrame;
  auto d = std::make_unique<keel::g1::Data<double>>();
  keel::g1::update(*d, q, v);
  Eigen::Matrix<double, 12, 12> A;
  Eigen::Matrix<double, 12, 1> b;
  for (int s = 0; s < 2; ++s) {
    const auto& J = d->J[OpFrame::left_sole + s];
    A.middleRows<6>(6 * s) = J.middleCols<12>(6);
    Eigen::Matrix<double, keel::g1::kNv, 1> vo = v;
    vo.segment<12>(6).setZero();
    b.segment<6>(6 * s) = -J * vo;
  }
  v.segment<12>(6) = A.fullPivLu().solve(b);
}

/// A perturbed, contact-consistent state number k (k ≥ 0): g1NominalStance(0) with the arm and
/// waist joints (15…28) moved by 0.05 sin(0.7 j + k) rad, v_i = 0.05 cos(1.3 i + 0.4 k), and the
/// leg rates then solved for zero sole velocity (g1ProjectOntoSoles). Set-up code only.
inline void g1PerturbedStance(int k, G1Config& q, Eigen::Matrix<double, keel::g1::kNv, 1>& v) {
  q = g1NominalStance(0.0);
  for (int j = 15; j < keel::g1::kNj; ++j) q[7 + j] += 0.05 * std::sin(0.7 * j + k);
  v.setZero();
  for (int i = 0; i < keel::g1::kNv; ++i) v[i] = 0.05 * std::cos(1.3 * i + 0.4 * k);
  g1ProjectOntoSoles(q, v);
}

/// Per foot g of the G1's 8 sole points (left 0–3, right 4–7) from the world-frame point forces
/// f (24) [N]: the friction utilisation |Σ f_t| / Σ f_n (a foot slides as one body) and the
/// normal load Σ f_n [N].
template <class VecF>
void g1FootLoads(const VecF& f, double (&utilisation)[2], double (&normal)[2]) {
  for (int g = 0; g < 2; ++g) {
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (int k = 4 * g; k < 4 * g + 4; ++k) F += f.template segment<3>(3 * k);
    utilisation[g] = F.template head<2>().norm() / F.z();
    normal[g] = F.z();
  }
}

}  // namespace keel::test
