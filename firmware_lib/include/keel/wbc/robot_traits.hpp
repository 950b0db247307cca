// The Robot traits type the WBC is templated on (one small struct per generated robot; see
// robots/g1.hpp and robots/tron1.hpp). Required members:
//
//   static constexpr int kNq, kNv, kNj;                  // sizes (floating base: kNv = 6 + kNj)
//   static constexpr int kNumContacts, kNumContactGroups; // point contacts, rigid groups (feet)
//   template <typename S> using Data = <generated>::Data<S>;   // codegen/README.md contract:
//        M, nle, J[], Jdot_v[], R_WF[], p_WF[], com, Jcom, Jcom_dot_v, Ag, Ag_dot_v
//   template <typename S> static void update(Data<S>&, const Eigen::Matrix<S, kNq, 1>& q,
//                                            const Eigen::Matrix<S, kNv, 1>& v);
//   static constexpr const double (&kPosLower)[kNj], (&kPosUpper)[kNj], (&kEffortLimit)[kNj];
//   static constexpr double kTotalMass;                  // [kg]
//   template <typename S> static void configureContacts(
//        ContactSet<S, kNumContacts, kNumContactGroups>&);  // frames, groups, group dims
#pragma once

#include "keel/wbc/contact/contact_set.hpp"

namespace keel::wbc {

/// Compile-time sizes of the controller's QP for a robot and a force model.
template <class Robot, class ForceModel>
struct WbcSizes {
  static constexpr int kNv = Robot::kNv;
  static constexpr int kNj = Robot::kNj;
  static constexpr int kNc = Robot::kNumContacts;
  static constexpr int kNg = Robot::kNumContactGroups;
  static constexpr int kNz = kNv + ForceModel::kCoords * kNc;
  static constexpr int kNEqMax = 6 + 6 * kNg;  ///< dynamics + contact/zero-wrench rows (≤ 6 per group)
  /// friction (5 per contact, or 1 with the cone) + torque limits + CoP (≤ 1 per contact) +
  /// joint-position limits (1 per joint)
  static constexpr int kNInMax = (ForceModel::kDirect ? 5 : 1) * kNc + kNj + kNc + kNj;
};

}  // namespace keel::wbc
