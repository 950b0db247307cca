// A small synthetic floating-base "robot" (2 joints, 2 point contacts) for controller plumbing
// tests that do not need real dynamics: the Data fields follow the codegen/README.md contract,
// filled by a smooth deterministic function of (q, v) with an SPD mass matrix.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include <keel/wbc/contact/contact_set.hpp>

namespace keel::test {

/// EffortLimit: τ_max of both joints [N·m]. IndefiniteMassAbove > 0: M(7, 7) is negated while
/// the second joint is beyond IndefiniteMassAbove/10 rad (M finite and symmetric but not positive
/// definite: a corrupted model that no input check can see, for the WBIC/WBLC projection status).
template <int EffortLimit, int IndefiniteMassAbove = 0>
struct MockRobotT {
  static constexpr int kNj = 2, kNv = 8, kNq = 9;
  static constexpr int kNumContacts = 2, kNumContactGroups = 2;
  static constexpr int kNumFrames = 3;  // 0 left contact, 1 right contact, 2 base
  static constexpr double kPosLower[kNj] = {-1.0, -1.0};
  static constexpr double kPosUpper[kNj] = {1.0, 1.0};
  static constexpr double kEffortLimit[kNj] = {double(EffortLimit), double(EffortLimit)};
  static constexpr double kTotalMass = 10.0;

  template <typename S>
  struct Data {
    Eigen::Matrix<S, kNv, kNv> M;
    Eigen::Matrix<S, kNv, 1> nle;
    Eigen::Matrix<S, 6, kNv> J[kNumFrames];
    Eigen::Matrix<S, 6, 1> Jdot_v[kNumFrames];
    Eigen::Matrix<S, 3, 3> R_WF[kNumFrames];
    Eigen::Matrix<S, 3, 1> p_WF[kNumFrames];
    Eigen::Matrix<S, 3, 1> com, Jcom_dot_v;
    Eigen::Matrix<S, 3, kNv> Jcom;
    Eigen::Matrix<S, 6, kNv> Ag;
    Eigen::Matrix<S, 6, 1> Ag_dot_v;
  };

  template <typename S>
  static void update(Data<S>& d, const Eigen::Matrix<S, kNq, 1>& q, const Eigen::Matrix<S, kNv, 1>& v) {
    using std::cos;
    using std::sin;
    Eigen::Matrix<S, kNv, kNv> B;
    for (int i = 0; i < kNv; ++i)
      for (int j = 0; j < kNv; ++j) B(i, j) = S(0.1) * sin(S(i + 2 * j) + q[7] + S(0.5) * q[8]);
    d.M = B * B.transpose() + S(2) * Eigen::Matrix<S, kNv, kNv>::Identity();
    d.M.template topLeftCorner<3, 3>() += S(kTotalMass) * Eigen::Matrix<S, 3, 3>::Identity();
    if (IndefiniteMassAbove > 0 && q[8] > S(IndefiniteMassAbove) / S(10)) d.M(7, 7) = -d.M(7, 7);
    for (int i = 0; i < kNv; ++i) d.nle[i] = S(0.3) * cos(S(i) + q[7]) + S(0.01) * v[i] * v[i];
    d.nle[2] += S(kTotalMass * 9.81);
    for (int f = 0; f < kNumFrames; ++f) {
      d.J[f].setZero();
      d.J[f].template block<3, 3>(0, 0).setIdentity();
      d.J[f].template block<3, 3>(3, 3).setIdentity();
      for (int j = 0; j < kNj; ++j)
        for (int r = 0; r < 3; ++r) d.J[f](r, 6 + j) = S(0.2) * cos(S(r + 3 * j + f) + q[7 + j]);
      d.J[f].template block<3, 3>(0, 3) << S(0), S(-0.7), S(0.1 * f), S(0.7), S(0), S(-0.1), S(-0.1 * f), S(0.1), S(0);
      d.Jdot_v[f] = S(0.01) * d.J[f] * v;
      d.R_WF[f].setIdentity();
      d.p_WF[f] = Eigen::Matrix<S, 3, 1>(S(0.05) * q[7], f == 0 ? S(0.1) : (f == 1 ? S(-0.1) : S(0)),
                                         f == 2 ? S(0.7) : S(0));
    }
    d.com = Eigen::Matrix<S, 3, 1>(q[0], q[1], q[2] - S(0.1));
    d.Jcom = d.J[2].template topRows<3>();
    d.Jcom_dot_v = d.Jdot_v[2].template head<3>();
    d.Ag.template topRows<3>() = S(kTotalMass) * d.Jcom;
    d.Ag.template bottomRows<3>() = d.M.template middleRows<3>(3);
    d.Ag_dot_v.setZero();
  }

  template <typename S>
  static void configureContacts(keel::wbc::ContactSet<S, kNumContacts, kNumContactGroups>& cs) {
    for (int c = 0; c < kNumContacts; ++c) {
      cs.group_of[c] = c;
      cs.contact_frame[c] = c;
      cs.group_frame[c] = c;
      cs.group_dim[c] = 3;
      cs.contact[c].setInContact(true);
    }
  }
};

/// Limits high enough for the equality-only test solver; MockRobotWeak's make it clamp.
using MockRobot = MockRobotT<1000>;
using MockRobotWeak = MockRobotT<5>;
/// M indefinite while q[8] > 0.5 rad (projection_status_test.cpp).
using MockRobotIndefinite = MockRobotT<1000, 5>;

}  // namespace keel::test
