// Robot traits of the LimX TRON1 point-foot biped for the WBC (robot_traits.hpp). Link keel::tron1.
//
// Contacts: one point per foot (op frames left_contact / right_contact, the bottom of the
// 0.032 m foot sphere along the shank's z; shared/models/README.md §2.5), each its own group with
// 3-D no-slip on that point. Rolling of the sphere is not modelled: the contact point is fixed on
// the shank, exact while the shank is upright and the foot does not roll.
#pragma once

#include <tron1_dynamics.hpp>
#include <tron1_model.hpp>

#include "keel/wbc/contact/contact_set.hpp"

namespace keel::wbc {

struct Tron1Robot {
  using OpFrame = keel::tron1::OpFrame;
  static constexpr int kNq = keel::tron1::kNq, kNv = keel::tron1::kNv, kNj = keel::tron1::kNj;
  static constexpr int kNumContacts = 2, kNumContactGroups = 2;
  static constexpr double kTotalMass = keel::tron1::kTotalMass;
  static constexpr const double (&kPosLower)[kNj] = keel::tron1::kPosLower;
  static constexpr const double (&kPosUpper)[kNj] = keel::tron1::kPosUpper;
  static constexpr const double (&kEffortLimit)[kNj] = keel::tron1::kEffortLimit;

  template <typename S>
  using Data = keel::tron1::Data<S>;

  template <typename S>
  static void update(Data<S>& d, const Eigen::Matrix<S, kNq, 1>& q, const Eigen::Matrix<S, kNv, 1>& v) {
    keel::tron1::update(d, q, v);
  }

  template <typename S>
  static void configureContacts(ContactSet<S, kNumContacts, kNumContactGroups>& cs) {
    const int frame[2] = {OpFrame::left_contact, OpFrame::right_contact};
    for (int c = 0; c < kNumContacts; ++c) {
      cs.group_of[c] = c;
      cs.contact_frame[c] = frame[c];
      cs.group_frame[c] = frame[c];
      cs.group_dim[c] = 3;
      cs.contact[c].setInContact(true);
    }
  }
};

}  // namespace keel::wbc
