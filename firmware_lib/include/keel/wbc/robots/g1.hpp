// Robot traits of the Unitree G1 (29 DoF) for the WBC (robot_traits.hpp). Link keel::g1.
//
// Contacts: the 8 sole points (op frames left_contact_0..3, right_contact_0..3: heel +y, heel −y,
// toe +y, toe −y; shared/models/README.md §1.6) in 2 groups (feet). No-slip is imposed per foot
// on the 6-D sole frame (left_sole / right_sole), which keeps A_eq full row rank.
#pragma once

#include <g1_dynamics.hpp>
#include <g1_model.hpp>

#include "keel/wbc/contact/contact_set.hpp"

namespace keel::wbc {

struct G1Robot {
  using OpFrame = keel::g1::OpFrame;
  static constexpr int kNq = keel::g1::kNq, kNv = keel::g1::kNv, kNj = keel::g1::kNj;
  static constexpr int kNumContacts = 8, kNumContactGroups = 2;
  static constexpr double kTotalMass = keel::g1::kTotalMass;
  static constexpr const double (&kPosLower)[kNj] = keel::g1::kPosLower;
  static constexpr const double (&kPosUpper)[kNj] = keel::g1::kPosUpper;
  static constexpr const double (&kEffortLimit)[kNj] = keel::g1::kEffortLimit;

  template <typename S>
  using Data = keel::g1::Data<S>;

  template <typename S>
  static void update(Data<S>& d, const Eigen::Matrix<S, kNq, 1>& q, const Eigen::Matrix<S, kNv, 1>& v) {
    keel::g1::update(d, q, v);
  }

  template <typename S>
  static void configureContacts(ContactSet<S, kNumContacts, kNumContactGroups>& cs) {
    for (int c = 0; c < kNumContacts; ++c) {
      cs.group_of[c] = c / 4;
      cs.contact_frame[c] = OpFrame::left_contact_0 + c;  // left_contact_0..3, right_contact_0..3
      cs.contact[c].setInContact(true);
    }
    cs.group_frame[0] = OpFrame::left_sole;
    cs.group_frame[1] = OpFrame::right_sole;
    cs.group_dim[0] = cs.group_dim[1] = 6;
  }
};

}  // namespace keel::wbc
