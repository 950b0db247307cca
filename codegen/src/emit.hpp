// Emitters: one per algorithm family. Each pass appends straight-line C++ for every body to a
// Code buffer; emit_dynamics.cpp composes them into the public functions.
//
// Generated-code quantities (all in World axes, reference point = the base origin at this
// instant, i.e. an inertial frame W' = W translated to p_WB; every result the API returns is
// independent of that choice of origin):
//   R_<b>  R_WB of body b            p_<b>  p_BaseB_W           (kinematics)
//   Sw_<b>, Sv_<b>  joint motion subspace S = [Sv; Sw] (Sv = p x Sw for a revolute joint)
//   v_<b>, w_<b>    spatial velocity [linear at the origin; angular]
//   a_<b>, al_<b>   spatial acceleration (bias: a = 0; optionally with the gravity offset)
//   c_<b>, h_<b> = m c, I_<b>  CoM, first moment, rotational inertia about the origin
//   hc_<b>, Ic_<b>  composite (subtree) first moment and inertia; the subtree mass is a literal
//   Ff_<b>, Fn_<b>  Ic_b S_b (CRBA force, also the centroidal column at the origin)
//   l_<b>, k_<b>    body momentum [linear; angular about the origin]
//   f_<b>, n_<b>, fc_<b>, nc_<b>  body and subtree forces (RNEA backward pass)
#pragma once

#include <map>
#include <set>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "model_builder.hpp"

namespace keel::codegen {

/// Exact double literal wrapped as S(...) (%.17g round-trips every double).
std::string lit(double x);
/// %.17g without the S() wrapper (for constexpr double tables).
std::string dbl(double x);

/// A buffer of generated statements with symbolic-zero tracking: a variable known to be zero at
/// generation time is never declared, and every term that uses it is dropped.
class Code {
 public:
  explicit Code(const Model& m) : model(m) {}
  const Model& model;
  std::ostringstream out;
  std::set<std::string> zeros;
  /// Expressions one pass leaves for a later pass of the same function (e.g. "LcB_x": the CoM
  /// in base coordinates from the centroidal CRBA, read by the momentum-rate pass).
  std::map<std::string, std::string> exported;

  bool isZero(const std::string& v) const { return zeros.count(v) > 0; }
  std::string indent = "  ";  ///< of the lines below: "    " inside an emitted loop body
  void line(const std::string& s) { out << indent << s << "\n"; }
  void comment(const std::string& s) { out << indent << "// " << s << "\n"; }
  /// Declare `type name = t0 + t1 + ...` dropping empty terms; all empty -> `name` is zero.
  void def(const std::string& type, const std::string& name, const std::vector<std::string>& terms);
  /// `name = t0 + t1 + ...;` into an existing array element; all empty -> `name` is zero.
  void assign(const std::string& name, const std::vector<std::string>& terms);
  /// `for (int Lj = lo; Lj < hi; ++Lj) { body }`, kept rolled (`#pragma GCC unroll 1`: GCC -O3
  /// peels short fixed-trip loops back into written-out code, and these loops exist to shrink it).
  void rolledLoop(int lo, int hi, const std::function<void()>& body);
  /// "a.cross(b)", or "" when either is zero.
  std::string cross(const std::string& a, const std::string& b) const;
  /// "a * k", or "" when a is zero.
  std::string scale(const std::string& a, const std::string& k) const;
  /// "a", or "" when a is zero.
  std::string ref(const std::string& a) const { return isZero(a) ? "" : a; }
  /// "-a", or "".
  std::string neg(const std::string& a) const { return isZero(a) ? "" : "-" + a; }
  /// Sum of terms, "" if none.
  static std::string sum(const std::vector<std::string>& terms);
  /// Sum of columns of matrix variable M weighted by constants w: "M.col(0) * S(w0) + ...".
  std::string colComb(const std::string& M, const Vec3& w) const;
  /// a.dot(b) or "" when either is zero.
  std::string dot(const std::string& a, const std::string& b) const;
  std::string str() const { return out.str(); }
};

/// Body variable suffix (the body's URDF link name) and joint names.
std::string bname(const Model& m, int b);
std::string jname(const Model& m, int b);
/// Body b's joint motion subspace S = [Sv; Sw] (World axes, base origin; emitMotionSubspaces):
/// elements of the arrays Sw[NV], Sv[NV] indexed by the joint's velocity index, "Sw[<v>]", so
/// that a loop over a run of joints can index them (emitFrameJacobian).
std::string swName(const Model& m, int b);
std::string svName(const Model& m, int b);
/// "array[v]": body b's entry of a per-joint workspace array indexed by velocity index (Sw, Sv,
/// the sin/cos arrays of emitJointSinCos).
std::string atV(const Model& m, const std::string& array, int b);

// --- kinematics family (emit_kinematics.cpp) ---
/// SinCos<S> array[nv]: array[v] = sinCos(q[v + nq - nv]) for every joint v (one
/// keel::math::sinCosArray call; entries of the base and of prismatic joints are not read).
void emitJointSinCos(Code& c, const std::string& array);
void emitKinematics(Code& c);                 ///< R_, p_ for every body, joint sin/cos once
/// d.R_WL/p_WL (when links), d.R_WF/p_WF and locals pF_<frame>
void emitLinkAndFrameOutputs(Code& c, bool links = true);
void emitFrameOutput(Code& c, const OpFrame& f);  ///< d.R_WF/p_WF[f] and the local pF_<f> of one frame
void emitMotionSubspaces(Code& c);            ///< Sw[nv], Sv[nv]
void emitFrameJacobians(Code& c);             ///< d.J[...]
void emitFrameJacobian(Code& c, const OpFrame& f);  ///< d.J[f] of one frame
void emitVelocities(Code& c);                 ///< v_, w_, vJ_, wJ_
enum class AccelMode { Bias, BiasWithGravity, Full };
void emitAccelerations(Code& c, AccelMode mode);  ///< a_, al_
void emitFrameDrifts(Code& c, bool gravity_in_accel);  ///< d.Jdot_v[...]
void emitFrameDrift(Code& c, const OpFrame& f, bool gravity_in_accel);  ///< d.Jdot_v[f] of one frame

// --- mass / CRBA family (emit_crba.cpp) ---
void emitBodyInertias(Code& c, bool rotational);   ///< c_, h_ and (rotational) I_
void emitComposites(Code& c, bool rotational);     ///< hc_ and (rotational) Ic_
void emitCrbaForces(Code& c, bool angular);        ///< Ff_ and (angular) Fn_
void emitMassMatrix(Code& c);                      ///< d.M

// --- RNEA family (emit_rnea.cpp) ---
void emitBodyForces(Code& c, bool angular);        ///< l_, k_, f_, n_ (angular: k_, n_)
void emitBackwardPass(Code& c, bool angular);      ///< fc_, nc_
void emitJointForces(Code& c, const std::string& out, bool add_armature_times_a);  ///< out = S^T fc
void emitGravity(Code& c);                         ///< d.g from composite first moments

// --- local-frame (body coordinates) recursions (emit_local.cpp) ---
enum class LocalRneaMode { Full, Nle, Gravity };
/// What a body-coordinate pass writes, and where its joint cos/sin come from.
struct LocalOutputs {
  /// "": the pass computes cos/sin itself (array Lsc[nv]); otherwise the array an earlier pass
  /// of the same function computed (emitKinematics: "sc").
  std::string sincos;
  // CRBA
  bool mass_matrix = true;    ///< d.M
  bool centroidal = false;    ///< d.com, d.Ag (floating base only)
  bool com_jacobian = false;  ///< d.Jcom = Ag[0:3, :] / m (with centroidal)
  bool gravity = false;       ///< d.g = S^T (Ic a_g) from the composites (needs R_<body> of emitKinematics)
  // RNEA at a = 0 (Nle)
  std::string tau;             ///< out = S^T f ("": not written)
  bool momentum_rate = false;  ///< d.Ag_dot_v (needs this function's centroidal CRBA pass before it)
  bool com_drift = false;      ///< d.Jcom_dot_v = Ag_dot_v[0:3] / m (with momentum_rate)
  bool momentum = false;       ///< d.hg = d.Ag v (needs d.Ag)
  bool frame_drifts = false;   ///< d.Jdot_v of every frame (needs R_<body> of emitKinematics)
};
/// out = S^T f by RNEA in body coordinates (Full: tau = M a + nle with armature; Nle: a = 0;
/// Gravity: v = 0, a = 0).
void emitLocalRnea(Code& c, LocalRneaMode mode, const std::string& out);
/// RNEA at a = 0 with the outputs of o (tau, momentum rate, frame drifts).
void emitLocalRnea(Code& c, LocalRneaMode mode, const LocalOutputs& o);
/// d.M by CRBA in body coordinates (armature on the joint diagonal).
void emitLocalCrba(Code& c, bool centroidal = false);  ///< d.M, or (centroidal, floating base only) d.com and d.Ag
/// CRBA in body coordinates with the outputs of o (M, centroidal map, Jcom, gravity).
void emitLocalCrba(Code& c, const LocalOutputs& o);

// --- centroidal family (emit_centroidal.cpp) ---
void emitCenterOfMass(Code& c);                    ///< d.com, local cG (CoM rel. origin)
void emitComJacobian(Code& c);                     ///< d.Jcom (needs Ff_)
void emitComDrift(Code& c, bool gravity_in_accel); ///< d.Jcom_dot_v (needs fc_ linear)
void emitCentroidalMatrix(Code& c);                ///< d.Ag (needs Ff_, Fn_, Ic_root)
void emitCentroidalMomentumAndDrift(Code& c, bool gravity_in_accel);  ///< d.hg, d.Ag_dot_v

// --- files (emit_model.cpp, emit_dynamics.cpp) ---
struct GeneratedFile {
  std::string name;
  std::string text;
};
std::string generatedBanner(const Model& m);
std::string emitModelHeader(const Model& m);
std::string emitDynamicsHeader(const Model& m);
std::string emitDynamicsSource(const Model& m);
std::vector<GeneratedFile> generateAll(const Model& m);

}  // namespace keel::codegen
