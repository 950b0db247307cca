// Footstep rule: instantaneous capture point (divergent component of motion) with a periodic-gait
// offset, clamped to the leg's reach.
//
// Linear inverted pendulum (LIP) of constant CoM height z_0 on a point foot p (the stance foot):
//   c̈ = ω₀² (c − p),  ω₀ = √(g / z_0).
// The instantaneous capture point ξ = c + ċ/ω₀ (Pratt, Carff, Drakunov & Goswami, "Capture point:
// a step toward humanoid push recovery", Humanoids 2006; the divergent component of motion of
// Englsberger, Ott & Albu-Schäffer, "Three-dimensional bipedal walking control based on divergent
// component of motion", IEEE T-RO 31(2), 2015) obeys ξ̇ = ω₀ (ξ − p), so with t_r left until the
// touch-down
//   ξ_td = p + e^{ω₀ t_r} (ξ − p).                                              (1)
// A foot placed at ξ_td stops the robot. For a periodic gait with step period T, step vector
// L = v_des T (in the heading frame) and step width w, placing the next foot at
//   p_next = ξ_td − b,   b = R_z(ψ_td) [ L_x / (e^{ω₀T} − 1),  L_y / (e^{ω₀T} − 1) − σ w / (e^{ω₀T} + 1) ]   (2)
// (σ = +1 for the left foot, −1 for the right) makes the DCM offset from the stance foot at every
// touch-down the periodic one: with ξ_k − p_k = b_k, (1) gives p_{k+1} + b_{k+1} = p_k + e^{ω₀T} b_k;
// forward p_{k+1} − p_k = L, b_{k+1} = b_k ⇒ b = L/(e^{ω₀T} − 1); laterally the feet alternate,
// p_{k+1} − p_k = ∓w, b_{k+1} = −b_k ⇒ |b| = w/(e^{ω₀T} + 1) (Englsberger 2015 §IV; the same
// "offset from the capture point" is the step rule of Khadiv et al., "Step timing adjustment",
// Humanoids 2016). Any deviation of ξ is corrected in one step (deadbeat DCM control): this is
// Raibert's foot-placement balance (Raibert 1986, ch. 2, p_foot = ċ T_st/2 + k_v (ċ − v_des)) in
// the form that is exact for the LIP.
//
// Reach: the result is clamped (closed form, no iteration) in the heading frame to a box about
// the CoM, x ∈ [−max_forward, max_forward], σ y ∈ [min_lateral, max_lateral], and to a minimum
// width from the stance foot (σ (p − p_stance)_y ≥ min_width: the legs never cross).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "keel/math/atan2.hpp"
#include "keel/math/sincos.hpp"

#include "keel/math/exp.hpp"

namespace keel::wbc::gait {

template <typename S>
struct Footstep {
  using V2 = Eigen::Matrix<S, 2, 1>;
  V2 p = V2::Zero();       ///< footstep (ground point) in W [m]
  V2 xi = V2::Zero();      ///< capture point now, c + ċ/ω₀ [m]
  V2 xi_td = V2::Zero();   ///< predicted capture point at touch-down, eq. (1) [m]
  V2 b = V2::Zero();       ///< periodic offset, eq. (2), in W [m]
  bool clamped = false;    ///< the reach box or the width limit changed p
};

template <typename S>
struct CapturePointFootstep {
  using V2 = Eigen::Matrix<S, 2, 1>;
  S omega0 = S(4.2);         ///< LIP frequency √(g/z_0) [1/s]
  S T_step = S(0.36);        ///< step period T (touch-down to touch-down) [s]
  S step_width = S(0.2);     ///< nominal lateral distance between the feet w [m]
  S max_forward = S(0.25);   ///< reach box half-length along the heading, about the CoM [m]
  S min_lateral = S(0.02);   ///< σ y of the foot about the CoM, lower bound [m]
  S max_lateral = S(0.3);    ///< σ y of the foot about the CoM, upper bound [m]
  S min_width = S(0.08);     ///< σ (p − p_stance)_y lower bound [m]
  S max_time_to_go = S(1);   ///< cap on t_r in eq. (1) [s] (bounds e^{ω₀ t_r})

  /// c_xy, cd_xy: CoM position [m] and velocity [m/s] in W; p_stance: stance foot in W [m];
  /// t_to_touchdown: t_r [s]; v_des: desired velocity in the heading frame [m/s]; yaw_td: heading
  /// at touch-down ψ_td [rad]; sigma: +1 left foot, −1 right foot.
  Footstep<S> place(const V2& c_xy, const V2& cd_xy, const V2& p_stance, S t_to_touchdown, const V2& v_des,
                    S yaw_td, S sigma) const {
    return place(c_xy, cd_xy, p_stance, t_to_touchdown, v_des, yaw_td, sigma, yaw_td);
  }

  /// As above, with the velocity part of b, L/(e^{ω₀T} − 1), rotated to the heading yaw_v [rad]
  /// instead of ψ_td (turning: the heading during the step that b sets, e.g. half-way through
  /// it); the width part and the reach box stay at ψ_td.
  Footstep<S> place(const V2& c_xy, const V2& cd_xy, const V2& p_stance, S t_to_touchdown, const V2& v_des,
                    S yaw_td, S sigma, S yaw_v) const {
    Footstep<S> out;
    S tr = t_to_touchdown > S(0) ? t_to_touchdown : S(0);
    if (tr > max_time_to_go) tr = max_time_to_go;
    out.xi = c_xy + cd_xy / omega0;
    out.xi_td = p_stance + keel::math::exp(omega0 * tr) * (out.xi - p_stance);
    const S eT = keel::math::exp(omega0 * T_step);
    const V2 b_v = v_des * (T_step / (eT - S(1)));        // velocity part (heading frame at yaw_v)
    const S b_w = -sigma * step_width / (eT + S(1));      // width part (lateral at yaw_td)
    S sy, cy;
    keel::math::sincos(yaw_td, sy, cy);
    S sv, cv;
    keel::math::sincos(yaw_v, sv, cv);
    out.b = V2(cv * b_v.x() - sv * b_v.y() - sy * b_w, sv * b_v.x() + cv * b_v.y() + cy * b_w);
    const V2 p = out.xi_td - out.b;
    // clamp in the heading frame about the CoM
    const V2 d = p - c_xy;
    S dx = cy * d.x() + sy * d.y(), dy = -sy * d.x() + cy * d.y();
    const S dx0 = dx, dy0 = dy;
    dx = dx > max_forward ? max_forward : (dx < -max_forward ? -max_forward : dx);
    S ly = sigma * dy;
    ly = ly > max_lateral ? max_lateral : (ly < min_lateral ? min_lateral : ly);
    // minimum width from the stance foot, in the same frame
    const V2 ds = p_stance - c_xy;
    const S ly_stance = sigma * (-sy * ds.x() + cy * ds.y());
    if (ly < ly_stance + min_width) ly = ly_stance + min_width;
    dy = sigma * ly;
    out.clamped = dx != dx0 || dy != dy0;
    out.p = c_xy + V2(cy * dx - sy * dy, sy * dx + cy * dy);
    return out;
  }
};

}  // namespace keel::wbc::gait
