// Swing-foot trajectory: from the lift-off point to the footstep in T_swing, with a lift.
//
//   horizontal  p_xy(t) = p0_xy + (p_f,xy − p0_xy) s(t/T_h),  s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (min-jerk,
//               zero velocity and acceleration at both ends; Flash & Hogan 1985), T_h = horizontal_end·T;
//               p_f may change every tick (the footstep rule re-plans): v, a are those of the
//               blend for the current p_f (the frame task's feedback absorbs the change);
//   vertical    two quintic segments (quintic.hpp): p0_z → z_g + apex_height on [0, T/2] at rest at both
//               ends, then the apex → z_g + touchdown_height on [T/2, T] ending with velocity
//               touchdown_velocity (≤ 0; 0: the foot arrives at rest) and zero acceleration;
//   after T     descent continuation: z = z_td + v_td (t − T), v_z = v_td, the footstep held, until
//               the contact is made (touchdown_velocity = 0: the foot waits at z_td).
// Swing-leg trajectories of this shape (lift, transfer, lower) are Raibert's (1986, ch. 5) and
// the usual ones of WBC walking controllers.
#pragma once

#include <Eigen/Core>

#include "keel/wbc/gait/quintic.hpp"

namespace keel::wbc::gait {

template <typename S>
struct SwingSample {
  using V3 = Eigen::Matrix<S, 3, 1>;
  V3 p = V3::Zero(), v = V3::Zero(), a = V3::Zero();  ///< [m], [m/s], [m/s²] in W
};

template <typename S>
struct SwingTrajectory {
  using V2 = Eigen::Matrix<S, 2, 1>;
  using V3 = Eigen::Matrix<S, 3, 1>;
  S T_swing = S(0.32);            ///< swing duration T [s], > 0
  S apex_height = S(0.08);        ///< apex height above the ground [m]
  S ground_height = S(0);         ///< z_g: height of the foot point when standing [m]
  S touchdown_height = S(0);      ///< z_td − z_g [m] (e.g. −1e-3: aim slightly into the ground)
  S touchdown_velocity = S(0);    ///< v_td ≤ 0 [m/s], vertical velocity at and after T
  S horizontal_end = S(1);        ///< T_h / T ∈ (0, 1]: the horizontal transfer ends at T_h

  /// Start a swing from the lift-off point p0 [m] (W); builds the vertical segments.
  void start(const V3& p0) {
    p0_ = p0;
    const S z_apex = ground_height + apex_height;
    const S z_td = ground_height + touchdown_height;
    up_ = Quintic<S>::hermite(p0.z(), S(0), S(0), z_apex, S(0), S(0), T_swing / S(2));
    down_ = Quintic<S>::hermite(z_apex, S(0), S(0), z_td, touchdown_velocity, S(0), T_swing / S(2));
  }

  const V3& liftOffPoint() const { return p0_; }

  /// Sample at time t ≥ 0 since lift-off [s] towards the footstep p_f (xy, W) [m].
  SwingSample<S> eval(S t, const V2& p_f) const {
    SwingSample<S> o;
    // horizontal min-jerk blend
    const S Th = horizontal_end * T_swing;
    S tau = t / Th;
    tau = tau < S(0) ? S(0) : (tau > S(1) ? S(1) : tau);
    const S s = tau * tau * tau * (S(10) + tau * (S(-15) + S(6) * tau));
    const S ds = (t > S(0) && t < Th) ? S(30) * tau * tau * (S(1) - tau) * (S(1) - tau) / Th : S(0);
    const S dds = (t > S(0) && t < Th) ? S(60) * tau * (S(1) - tau) * (S(1) - S(2) * tau) / (Th * Th) : S(0);
    const V2 d = p_f - p0_.template head<2>();
    o.p.template head<2>() = p0_.template head<2>() + s * d;
    o.v.template head<2>() = ds * d;
    o.a.template head<2>() = dds * d;
    // vertical
    const S Th2 = T_swing / S(2);
    if (t < Th2) {
      up_.eval(t, &o.p.z(), &o.v.z(), &o.a.z());
    } else if (t <= T_swing) {
      down_.eval(t - Th2, &o.p.z(), &o.v.z(), &o.a.z());
    } else {
      o.p.z() = ground_height + touchdown_height + touchdown_velocity * (t - T_swing);
      o.v.z() = touchdown_velocity;
      o.a.z() = S(0);
    }
    return o;
  }

 private:
  V3 p0_ = V3::Zero();
  Quintic<S> up_, down_;
};

}  // namespace keel::wbc::gait
