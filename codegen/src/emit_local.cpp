// Local-frame (body-coordinates) recursions, RobCoGen style (Featherstone RBDA ch. 5-6 in link
// coordinates): every quantity is expressed in its own body frame, so the body inertias are
// generation-time constants, a joint's motion subspace is a constant (usually unit) axis, and
// the parent -> child transform X_i = (R_PJ Rq(q), p_PJ) is folded to literals except for the
// joint's cos/sin. The generator works on scalar components with constant propagation: every
// component known at generation time (zero, one, a literal) is folded and never emitted.
//   RNEA (RBDA table 5.1): v_i = X_i v_p + S_i qd_i, a_i = X_i a_p + S_i qdd_i + v_i x S_i qd_i,
//     f_i = I_i a_i + v_i x* I_i v_i, f_p += X_i^T f_i, tau_i = S_i^T f_i.
//   CRBA (RBDA table 6.2): Ic_p += X_i^T Ic_i X_i, F = Ic_i S_i, M_ii = S_i^T F, then
//     F = X_j^T F, M_{p(j) i} = S_{p(j)}^T F up to the root.
// Spatial vectors are [linear; angular] at the body origin, body axes (conventions.hpp).
#include <algorithm>
#include <cmath>
#include <functional>

#include "emit.hpp"

namespace keel::codegen {
namespace {

/// A scalar expression with generation-time constant folding: zero, a literal, or code.
struct Ex {
  bool cst = true;
  double k = 0;
  std::string e;
  static Ex num(double x) { return {true, x, ""}; }
  static Ex sym(const std::string& s) { return {false, 0, s}; }
  bool zero() const { return cst && k == 0; }
  bool simple() const { return cst || e.find(' ') == std::string::npos; }
  std::string str() const { return cst ? lit(k) : e; }
};

std::string paren(const std::string& s) {
  return s.find(' ') == std::string::npos ? s : "(" + s + ")";
}

/// True when a is "-X" with X one token or one parenthesised group (a pure negation).
bool pureNeg(const Ex& a) {
  if (a.cst || a.e.size() < 2 || a.e[0] != '-') return false;
  const std::string x = a.e.substr(1);
  if (x.find(' ') == std::string::npos) return true;
  if (x.front() != '(' || x.back() != ')') return false;
  int depth = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    depth += x[i] == '(' ? 1 : x[i] == ')' ? -1 : 0;
    if (depth == 0 && i + 1 < x.size()) return false;  // "(a) * (b)": not one group
  }
  return true;
}
/// X of a pure negation "-X", without its outer parentheses.
Ex negated(const Ex& a) {
  std::string x = a.e.substr(1);
  if (x.front() == '(') x = x.substr(1, x.size() - 2);
  return Ex::sym(x);
}
Ex neg(const Ex& a);
Ex add(const Ex& a, const Ex& b) {
  if (a.zero()) return b;
  if (b.zero()) return a;
  if (a.cst && b.cst) return Ex::num(a.k + b.k);
  const std::string sb = b.str();
  if (sb[0] == '-') return Ex::sym(a.str() + " - " + sb.substr(1));
  // (-x) + y == y - x exactly in IEEE arithmetic (signed zeros included): no negation emitted.
  if (pureNeg(a)) return Ex::sym(sb + " - " + paren(negated(a).e));
  return Ex::sym(a.str() + " + " + sb);
}
Ex neg(const Ex& a) {
  if (a.cst) return Ex::num(-a.k);
  if (a.e[0] == '-' && a.e.find(" + ") == std::string::npos && a.e.find(" - ") == std::string::npos)
    return Ex::sym(a.e.substr(1));
  return Ex::sym("-" + paren(a.e));
}
Ex sub(const Ex& a, const Ex& b) { return add(a, neg(b)); }
Ex mul(const Ex& a, const Ex& b) {
  if (a.zero() || b.zero()) return Ex::num(0);
  if (a.cst && b.cst) return Ex::num(a.k * b.k);
  // (-x) * y == -(x * y) exactly: move negations out of products so sums absorb them.
  if (pureNeg(a)) return neg(mul(negated(a), b));
  if (pureNeg(b)) return neg(mul(a, negated(b)));
  if (b.cst) return mul(b, a);
  if (a.cst) {
    if (a.k == 1) return b;
    if (a.k < 0) return neg(mul(Ex::num(-a.k), b));
    return Ex::sym(lit(a.k) + " * " + paren(b.e));
  }
  return Ex::sym(paren(a.e) + " * " + paren(b.e));
}

struct V {
  Ex c[3];
};
V vnum(const Vec3& x) { return {{Ex::num(x[0]), Ex::num(x[1]), Ex::num(x[2])}}; }
V vsym(const std::string& base, int offset) {
  V r;
  for (int k = 0; k < 3; ++k) r.c[k] = Ex::sym(base + "[" + std::to_string(offset + k) + "]");
  return r;
}
V vadd(const V& a, const V& b) { return {{add(a.c[0], b.c[0]), add(a.c[1], b.c[1]), add(a.c[2], b.c[2])}}; }
V vsub(const V& a, const V& b) { return {{sub(a.c[0], b.c[0]), sub(a.c[1], b.c[1]), sub(a.c[2], b.c[2])}}; }
V vscale(const V& a, const Ex& s) { return {{mul(a.c[0], s), mul(a.c[1], s), mul(a.c[2], s)}}; }
V vcross(const V& a, const V& b) {
  V r;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    r.c[i] = sub(mul(a.c[j], b.c[k]), mul(a.c[k], b.c[j]));
  }
  return r;
}
/// x with its z component less k.
V sub3(const V& x, const Ex& k) { return {{x.c[0], x.c[1], sub(x.c[2], k)}}; }
Ex vdot(const V& a, const V& b) { return add(add(mul(a.c[0], b.c[0]), mul(a.c[1], b.c[1])), mul(a.c[2], b.c[2])); }

/// Symmetric 3x3 (xx, yy, zz, xy, xz, yz).
struct SY {
  Ex e[6];
  static int slot(int i, int j) {
    if (i == j) return i;
    if (i > j) std::swap(i, j);
    return i == 0 ? (j == 1 ? 3 : 4) : 5;
  }
  const Ex& at(int i, int j) const { return e[slot(i, j)]; }
};
SY snum(const Mat3& I) {
  SY s;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) s.e[SY::slot(i, j)] = Ex::num(I(i, j));
  return s;
}
V smul(const SY& I, const V& w) {
  V r;
  for (int i = 0; i < 3; ++i) r.c[i] = add(add(mul(I.at(i, 0), w.c[0]), mul(I.at(i, 1), w.c[1])), mul(I.at(i, 2), w.c[2]));
  return r;
}

struct MX {
  Ex e[3][3];
};
MX mnum(const Mat3& R) {
  MX m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.e[i][j] = Ex::num(R(i, j));
  return m;
}
V mmul(const MX& R, const V& x) {
  V r;
  for (int i = 0; i < 3; ++i) r.c[i] = add(add(mul(R.e[i][0], x.c[0]), mul(R.e[i][1], x.c[1])), mul(R.e[i][2], x.c[2]));
  return r;
}
V mtmul(const MX& R, const V& x) {
  V r;
  for (int i = 0; i < 3; ++i) r.c[i] = add(add(mul(R.e[0][i], x.c[0]), mul(R.e[1][i], x.c[1])), mul(R.e[2][i], x.c[2]));
  return r;
}

/// The entries of a generated Mat3<S> variable (column-major members: m.c[col].v[row]).
MX symMat(const std::string& name) {
  MX r;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      r.e[row][col] = Ex::sym(name + ".c[" + std::to_string(col) + "].v[" + std::to_string(row) + "]");
  return r;
}

/// Emits `const S name = e;` unless e is already a literal or a plain name; returns the reference.
Ex declS(Code& c, const std::string& name, const Ex& e) {
  if (e.simple()) return e;
  c.line("const S " + name + " = " + e.e + ";");
  return Ex::sym(name);
}
V declV(Code& c, const std::string& name, const V& x) {
  V r;
  for (int k = 0; k < 3; ++k) r.c[k] = declS(c, name + "_" + "xyz"[k], x.c[k]);
  return r;
}
SY declSym(Code& c, const std::string& name, const SY& s) {
  static const char* kSlot[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
  SY r;
  for (int k = 0; k < 6; ++k) r.e[k] = declS(c, name + "_" + kSlot[k], s.e[k]);
  return r;
}
MX declM(Code& c, const std::string& name, const MX& m) {
  MX r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.e[i][j] = declS(c, name + "_" + std::to_string(i) + std::to_string(j), m.e[i][j]);
  return r;
}

/// R I R^T through T = R I (named), symmetric result.
SY rotSym(Code& c, const std::string& name, const MX& R, const SY& I) {
  MX T;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      T.e[i][j] = add(add(mul(R.e[i][0], I.at(0, j)), mul(R.e[i][1], I.at(1, j))), mul(R.e[i][2], I.at(2, j)));
  T = declM(c, name + "T", T);
  SY r;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      r.e[SY::slot(i, j)] = add(add(mul(T.e[i][0], R.e[j][0]), mul(T.e[i][1], R.e[j][1])), mul(T.e[i][2], R.e[j][2]));
  return declSym(c, name, r);
}

bool isIdentity(const Mat3& R) { return R == Mat3::Identity(); }

/// The transform parent -> child of a body: R = R_PJ Rq(q) (child axes -> parent axes) and the
/// child origin r in the parent frame (constant for a revolute joint).
struct JointX {
  MX Rpj, Rq;
  bool rpj_identity = true;
  V r;
  V Sv, Sw;  ///< motion subspace in the child frame (constant)
  std::string n;
  /// parent axes -> child axes: R^T x.
  V toChild(Code& c, const std::string& name, const V& x) const {
    V y = x;
    if (!rpj_identity) y = declV(c, name + "p", mtmul(Rpj, x));
    return declV(c, name, mtmul(Rq, y));
  }
  /// child axes -> parent axes: R x.
  V toParent(Code& c, const std::string& name, const V& x) const {
    V y = declV(c, name + (rpj_identity ? "" : "q"), mmul(Rq, x));
    if (!rpj_identity) y = declV(c, name, mmul(Rpj, y));
    return y;
  }
  SY symToParent(Code& c, const std::string& name, const SY& I) const {
    SY y = rotSym(c, name + (rpj_identity ? "" : "q"), Rq, I);
    if (!rpj_identity) y = rotSym(c, name, Rpj, y);
    return y;
  }
};

/// Returns the transform of body b's joint (emits the prismatic offset or the Rodrigues rotation;
/// cos and sin come from emitJointSinCos(c, sc), which must have been emitted first).
JointX jointTransform(Code& c, int b, bool emit_code, const std::string& sc) {
  const Model& m = c.model;
  const Body& B = m.bodies[b];
  const Joint& J = m.joints[B.joint];
  JointX X;
  X.n = bname(m, b);
  X.Rpj = mnum(B.X_PJ.R);
  X.rpj_identity = isIdentity(B.X_PJ.R);
  X.Rq = mnum(Mat3::Identity());
  X.r = vnum(B.X_PJ.p);
  const std::string qi = "q[" + std::to_string(J.q) + "]";
  if (J.type == JointType::Prismatic) {
    X.Sv = vnum(J.axis);
    X.Sw = vnum(Vec3::Zero());
    // r = p_PJ + R_PJ a q
    V ra = vscale(mmul(X.Rpj, vnum(J.axis)), Ex::sym(qi));
    X.r = emit_code ? declV(c, "Lr_" + X.n, vadd(X.r, ra)) : vadd(X.r, ra);
    return X;
  }
  X.Sv = vnum(Vec3::Zero());
  X.Sw = vnum(J.axis);
  const std::string cq = atV(m, sc, b) + ".c", sq = atV(m, sc, b) + ".s";
  const Ex C = Ex::sym(cq), Sn = Ex::sym(sq);
  if (J.axis_index >= 0) {
    const int k = J.axis_index, i = (k + 1) % 3, j = (k + 2) % 3;
    const Ex s = J.axis_sign > 0 ? Sn : neg(Sn);
    // rotation about e_k by the signed angle: R e_i = c e_i + s e_j, R e_j = -s e_i + c e_j.
    X.Rq.e[i][i] = C;
    X.Rq.e[j][j] = C;
    X.Rq.e[j][i] = s;
    X.Rq.e[i][j] = neg(s);
  } else {
    // Rodrigues: Rq = 1 + sin q [a]x + (1 - cos q) [a]x^2.
    Mat3 K;
    K << 0, -J.axis.z(), J.axis.y(), J.axis.z(), 0, -J.axis.x(), -J.axis.y(), J.axis.x(), 0;
    const Mat3 K2 = K * K;
    const Ex vq = emit_code ? declS(c, "Lvq_" + J.name, Ex::sym("S(1) - " + cq)) : Ex::sym("Lvq_" + J.name);
    MX R;
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col)
        R.e[r][col] = add(add(Ex::num(r == col ? 1 : 0), mul(Ex::num(K(r, col)), Sn)), mul(Ex::num(K2(r, col)), vq));
    X.Rq = emit_code ? declM(c, "LRq_" + X.n, R) : R;
  }
  return X;
}

/// Body inertia about the body origin (body axes): first moment h = m c and I_O.
void bodyInertia(const Body& B, Vec3* h, Mat3* I) {
  const MassProperties& mp = B.mp;
  if (!(mp.mass > 0)) {
    h->setZero();
    I->setZero();
    return;
  }
  const Vec3& cm = mp.com;
  *h = mp.mass * cm;
  *I = mp.I_c + mp.mass * (cm.squaredNorm() * Mat3::Identity() - cm * cm.transpose());
}

std::string idx(int i) { return std::to_string(i); }

}  // namespace

void emitLocalRnea(Code& c, LocalRneaMode mode, const std::string& out) {
  LocalOutputs o;
  o.tau = out;
  emitLocalRnea(c, mode, o);
}

void emitLocalRnea(Code& c, LocalRneaMode mode, const LocalOutputs& o) {
  const Model& m = c.model;
  const std::string& out = o.tau;
  const int nb = int(m.bodies.size());
  const bool full = mode == LocalRneaMode::Full;
  const bool moving = mode != LocalRneaMode::Gravity;  // Gravity: v = 0, a = 0
  c.comment(std::string("---- RNEA in body coordinates (RBDA table 5.1): ") +
            (full ? "tau = M a + C v + g" : moving ? "nle = C v + g (a = 0)" : "g (v = 0, a = 0)"));
  std::vector<V> w(nb), vv(nb), al(nb), a(nb), f(nb), n(nb);
  std::vector<JointX> X(nb);
  const std::string sc = o.sincos.empty() ? "Lsc" : o.sincos;
  if (o.sincos.empty()) emitJointSinCos(c, sc);
  const double G = 9.81;  // keel::kGravity (static_assert in the generated code)
  // Root: body-frame base velocity; the gravity offset a_0 = -g expressed in base axes.
  if (m.floating) {
    vv[0] = moving ? vsym("v", 0) : vnum(Vec3::Zero());
    w[0] = moving ? vsym("v", 3) : vnum(Vec3::Zero());
    // R_WB^T e_z = the third row of R_WB (unit quaternion x, y, z, w = q[3..6]).
    const std::string x = "q[3]", y = "q[4]", z = "q[5]", ww = "q[6]";
    V gz;
    gz.c[0] = declS(c, "Lgz_x", Ex::sym(lit(2 * G) + " * (" + x + " * " + z + " - " + ww + " * " + y + ")"));
    gz.c[1] = declS(c, "Lgz_y", Ex::sym(lit(2 * G) + " * (" + y + " * " + z + " + " + ww + " * " + x + ")"));
    gz.c[2] = declS(c, "Lgz_z", Ex::sym(lit(G) + " - " + lit(2 * G) + " * (" + x + " * " + x + " + " + y + " * " + y + ")"));
    a[0] = full ? declV(c, "La_" + bname(m, 0), vadd(vsym("a", 0), gz)) : gz;
    al[0] = full ? vsym("a", 3) : vnum(Vec3::Zero());
  } else {
    vv[0] = w[0] = al[0] = vnum(Vec3::Zero());
    a[0] = vnum(Vec3(0, 0, G));
  }
  auto forward = [&](int b) {
    const Body& B = m.bodies[b];
    const std::string nm = bname(m, b);
    if (b > 0) {
      const int P = B.parent;
      const Joint& J = m.joints[B.joint];
      X[b] = jointTransform(c, b, true, sc);
      const JointX& x = X[b];
      const Ex qd = moving ? Ex::sym("v[" + idx(J.v) + "]") : Ex::num(0);
      const V wp = x.toChild(c, "Lwp_" + nm, w[P]);
      const V vp = x.toChild(c, "Lvp_" + nm, vadd(vv[P], vcross(w[P], x.r)));
      w[b] = declV(c, "Lw_" + nm, vadd(wp, vscale(x.Sw, qd)));
      vv[b] = declV(c, "Lv_" + nm, vadd(vp, vscale(x.Sv, qd)));
      // a_i = X a_p + S qdd + [vp; wp] x (S qd)
      const V alp = x.toChild(c, "Lalp_" + nm, al[P]);
      const V ap = x.toChild(c, "Lap_" + nm, vadd(a[P], vcross(al[P], x.r)));
      V alb = vadd(alp, vscale(vcross(wp, x.Sw), qd));
      V ab = vadd(ap, vscale(vadd(vcross(wp, x.Sv), vcross(vp, x.Sw)), qd));
      if (full) {
        const Ex qdd = Ex::sym("a[" + idx(J.v) + "]");
        alb = vadd(alb, vscale(x.Sw, qdd));
        ab = vadd(ab, vscale(x.Sv, qdd));
      }
      al[b] = declV(c, "Lal_" + nm, alb);
      a[b] = declV(c, "La_" + nm, ab);
    }
    if (!(B.mp.mass > 0)) {
      f[b] = n[b] = vnum(Vec3::Zero());
      return;
    }
    // Body force at the CoM C (c = p_OC, I_C about the CoM), then moved to the body origin:
    //   l = m (v + w x c), f = m (a + al x c) + w x l, n = I_C al + w x (I_C w) + c x f
    // (RBDA eq. 2.67 at C, where v_C x l = 0; fewer products than at the origin).
    const Ex M = Ex::num(B.mp.mass);
    const V C = vnum(B.mp.com);
    const SY Icm = snum(B.mp.I_c);
    const V l = declV(c, "Ll_" + nm, vscale(vadd(vv[b], vcross(w[b], C)), M));
    const V k = declV(c, "Lk_" + nm, smul(Icm, w[b]));
    f[b] = declV(c, "Lf_" + nm, vadd(vscale(vadd(a[b], vcross(al[b], C)), M), vcross(w[b], l)));
    n[b] = declV(c, "Ln_" + nm, vadd(vadd(smul(Icm, al[b]), vcross(w[b], k)), vcross(C, f[b])));
  };
  std::vector<V> fc(nb), nc(nb);
  auto backward = [&](int b) {
    const std::string nm = bname(m, b);
    V F = f[b], N = n[b];
    for (int ch : m.bodies[b].children) {
      const JointX& x = X[ch];
      const std::string cn = bname(m, ch);
      const V fr = x.toParent(c, "Lfr_" + cn, fc[ch]);
      const V nr = declV(c, "Lnr_" + cn, vadd(x.toParent(c, "Lnq_" + cn, nc[ch]), vcross(x.r, fr)));
      F = vadd(F, fr);
      N = vadd(N, nr);
    }
    fc[b] = declV(c, "Lfc_" + nm, F);
    nc[b] = declV(c, "Lnc_" + nm, N);
    if (b == 0) return;
    const Joint& J = m.joints[m.bodies[b].joint];
    Ex t = add(vdot(X[b].Sv, fc[b]), vdot(X[b].Sw, nc[b]));
    if (full && J.armature != 0) t = add(t, mul(Ex::num(J.armature), Ex::sym("a[" + idx(J.v) + "]")));
    if (!out.empty()) c.line(out + "[" + idx(J.v) + "] = " + t.str() + ";");
  };
  auto hasFrame = [&](int b) {
    for (const OpFrame& f : m.frames)
      if (f.body == b) return true;
    return false;
  };
  auto frameDrifts = [&](int b) {
    // Classical acceleration of the frame origin r (body coordinates): a + al x r + w x (v + w x r)
    // (RBDA eq. 2.47), to World axes by R_<body> of emitKinematics; a carries the gravity
    // offset R^T (0, 0, G), which R_<body> maps back to (0, 0, G) exactly in the algebra.
    if (hasFrame(b)) c.comment("frame drifts Jdot v = [R (a + al x r + w x (v + w x r)) - (0, 0, G); R al] (a = 0, World)");
    for (const OpFrame& f : m.frames) {
      if (f.body != b) continue;
      const std::string fn = f.name;
      const MX R = symMat("R_" + bname(m, b));
      const V rF = vnum(f.X_BF.p);
      const V pd = declV(c, "Lpd_" + fn, vadd(vv[b], vcross(w[b], rF)));
      const V acc = declV(c, "Lacc_" + fn, vadd(vadd(a[b], vcross(al[b], rF)), vcross(w[b], pd)));
      const V lin = mmul(R, acc), ang = mmul(R, al[b]);
      const std::string J = "d.Jdot_v[OpFrame::" + fn + "]";
      for (int k = 0; k < 3; ++k) {
        c.line(J + "[" + idx(k) + "] = " + (k == 2 ? sub(lin.c[k], Ex::num(G)) : lin.c[k]).str() + ";");
        c.line(J + "[" + idx(3 + k) + "] = " + ang.c[k].str() + ";");
      }
    }
  };
  // Depth first: a subtree's forward pass, then its backward pass, before the next subtree. The
  // values are the same as forward-all-then-backward-all (the same expressions), but only the
  // current path's quantities are live, not every body's force (G1: 180 values) until a
  // separate backward loop. Measured: G1 nonLinearEffects 0.88 -> 0.85 us, update's nle pass
  // 9.0 k -> 8.7 k instructions (the CRBA's interleaved columns: 9.8 k -> 9.4 k).
  std::function<void(int)> visit = [&](int b) {
    forward(b);
    if (o.frame_drifts) frameDrifts(b);
    for (int ch : m.bodies[b].children) visit(ch);
    backward(b);
  };
  c.comment("depth first: forward pass of a body, its subtrees, then f_p += X^T f (child axes -> parent axes)");
  visit(0);
  if (m.floating && !out.empty())
    for (int k = 0; k < 3; ++k) {
      c.line(out + "[" + idx(k) + "] = " + fc[0].c[k].str() + ";");
      c.line(out + "[" + idx(3 + k) + "] = " + nc[0].c[k].str() + ";");
    }
  if (o.momentum_rate && m.floating) {
    // fc_0, nc_0 = the whole robot's rate of momentum change at the base origin (base axes) plus
    // the gravity offset's share [m gz; hc_0 x gz]. About the CoM (c_B = hc_0 / m, so the
    // offset's moment cancels) and in World axes (Orin & Goswami 2013, hdot_G = Ag a + Agdot v):
    // Ag_dot_v = [R fc_0 - (0, 0, m G); R (nc_0 - c_B x fc_0)].
    c.comment("momentum rate at a = 0 about the CoM: Ag_dot_v = [R_WB fc - (0, 0, m G); R_WB (nc - c_B x fc)]");
    V cB;
    for (int k = 0; k < 3; ++k) {
      const auto it = c.exported.find(std::string("LcB_") + "xyz"[k]);
      cB.c[k] = it == c.exported.end() ? Ex::sym("LcB_missing") : Ex::sym(it->second);
    }
    const MX R = symMat("LR_WB");
    const V lin = declV(c, "LhdotL", sub3(mmul(R, fc[0]), Ex::num(m.total_mass * G)));
    const V ang = mmul(R, declV(c, "LhdotB", vsub(nc[0], vcross(cB, fc[0]))));
    for (int k = 0; k < 3; ++k) {
      c.line("d.Ag_dot_v[" + idx(k) + "] = " + lin.c[k].str() + ";");
      c.line("d.Ag_dot_v[" + idx(3 + k) + "] = " + ang.c[k].str() + ";");
    }
    if (o.com_drift)
      for (int k = 0; k < 3; ++k)
        c.line("d.Jcom_dot_v[" + idx(k) + "] = " + mul(Ex::num(1.0 / m.total_mass), lin.c[k]).str() + ";");
  }
  if (o.momentum) {
    // One loop over the columns, six running sums: per row the same left-to-right sum
    // Ag(k,0) v0 + Ag(k,1) v1 + ... as written out (bitwise), in ~0.2 kB of code instead of ~3.
    c.comment("centroidal momentum hg = Ag v (row sums left to right over the columns)");
    for (int k = 0; k < 6; ++k) c.line("S Lhg_" + idx(k) + " = d.Ag(" + idx(k) + ", 0) * v[0];");
    if (m.nv > 1) {
      c.line("for (int Lj = 1; Lj < " + idx(m.nv) + "; ++Lj) {");
      c.indent = "    ";
      for (int k = 0; k < 6; ++k) c.line("Lhg_" + idx(k) + " += d.Ag(" + idx(k) + ", Lj) * v[Lj];");
      c.indent = "  ";
      c.line("}");
    }
    for (int k = 0; k < 6; ++k) c.line("d.hg[" + idx(k) + "] = Lhg_" + idx(k) + ";");
  }
}

void emitLocalCrba(Code& c, bool centroidal) {
  LocalOutputs o;
  o.mass_matrix = !centroidal;
  o.centroidal = centroidal;
  emitLocalCrba(c, o);
}

void emitLocalCrba(Code& c, const LocalOutputs& o) {
  const Model& m = c.model;
  const int nb = int(m.bodies.size());
  const bool mass = o.mass_matrix, centroidal = o.centroidal && m.floating;
  c.comment(!mass ? "---- centroidal map from the body-coordinate CRBA: Ag = X*_GB M[0:6, :] (Orin & Goswami 2013)"
                  : centroidal ? "---- CRBA in body coordinates (RBDA table 6.2), armature on the joint diagonal; Ag = X*_GB M[0:6, :]"
                               : "---- CRBA in body coordinates (RBDA table 6.2), armature on the joint diagonal");
  std::vector<JointX> X(nb);
  const std::string sc = o.sincos.empty() ? "Lsc" : o.sincos;
  if (o.sincos.empty()) emitJointSinCos(c, sc);
  for (int b = 1; b < nb; ++b) X[b] = jointTransform(c, b, true, sc);
  c.comment("composite inertias (subtree mass: a literal; first moment hc, inertia Ic about the body origin) and M columns");
  std::vector<V> hc(nb);
  std::vector<SY> Ic(nb);
  const double G = 9.81;  // keel::kGravity (static_assert in the generated code)
  /// Third row of R_<body> (emitKinematics): R^T e_z, the body's axes' view of "up".
  auto up = [&](int b) {
    const MX R = symMat("R_" + bname(m, b));
    return V{{R.e[2][0], R.e[2][1], R.e[2][2]}};
  };
  // Gravity (o.gravity), body by body after its composite: the RNEA at v = 0, a = 0 in body
  // coordinates accelerates every body by a_g = R^T (0, 0, G), so the subtree force at joint i is
  // Ic_i a_g = [m_i a_g; hc_i x a_g] and g_i = S_i^T of it; the root's is the floating-base row.
  auto gravityAt = [&](int b) {
    const V u = up(b);
    if (b > 0) {
      const Joint& J = m.joints[m.bodies[b].joint];
      const Ex t = add(vdot(X[b].Sv, vscale(u, Ex::num(m.bodies[b].subtree_mass))), vdot(X[b].Sw, vcross(hc[b], u)));
      c.line("d.g[" + idx(J.v) + "] = " + mul(Ex::num(G), t).str() + ";");
    } else if (m.floating) {
      const V hu = vcross(hc[0], u);
      for (int k = 0; k < 3; ++k) {
        c.line("d.g[" + idx(k) + "] = " + mul(Ex::num(G * m.total_mass), u.c[k]).str() + ";");
        c.line("d.g[" + idx(3 + k) + "] = " + mul(Ex::num(G), hu.c[k]).str() + ";");
      }
    }
  };
  auto sdot = [&](int b, const V& F, const V& N) { return add(vdot(X[b].Sv, F), vdot(X[b].Sw, N)); };
  // Subtree-block walks (floating base). Column i's first step, from body i to its parent, is
  // written out with the sparsity of F = Ic_i S_i; from there on its [F; N] waits in memory in
  // the column's root rows (d.M(0:6, i), or d.Ag(0:6, i)), and the step of every later body j
  // (X_j^T, then M_{p(j) i} = S_{p(j)}^T F) is one loop over the columns of j's descendants,
  // contiguous v indices in depth-first order: the CRBA's F[:, subtree(j)] = X_j^T F[:, subtree(j)]
  // (Featherstone RBDA sec. 6.2; Pinocchio's CRBA moves its F the same way). Every column sees
  // the same operations in the same order as in a written-out walk, so the outputs are bitwise
  // the same; only zero components are no longer skipped after the first step (exact in IEEE
  // arithmetic: x + 0 y = x). Code: one loop body per body instead of one block per (column,
  // ancestor) pair. G1 (GCC 12 -O3): updateCrbaLocal 44.9 -> 34.2 kB, crbaLocal 65.0 -> 53.8 kB;
  // +20 % instructions in crba, but update 4.01 -> 3.74 us and A + Adot v 2.49 -> 2.35 us
  // (interleaved medians): the straight-line code streams from L2, so its bytes, not its
  // instruction count, bound the large functions (codegen/README.md, "Known limit").
  // A fixed base has no root rows to keep the columns in: its walks stay written out.
  const bool blocks = m.floating;
  const std::string store = mass ? "d.M(" : "d.Ag(";
  // One step of column `col` at body j: [F; N] in body j's axes -> its parent's, M_{p(j) col};
  // at the root the column's final base rows (and M's symmetric entries); with blocks, [F; N]
  // is stored for the next body's step.
  auto step = [&](int j, const std::string& col, const std::string& tag, V& F, V& N) {
    const int P = m.bodies[j].parent;
    const JointX& x = X[j];
    F = x.toParent(c, "LF_" + tag, F);
    N = declV(c, "LN_" + tag, vadd(x.toParent(c, "LNq_" + tag, N), vcross(x.r, F)));
    if (P == 0) {
      for (int k = 0; k < 3; ++k) {
        if (mass) {
          c.line("d.M(" + idx(k) + ", " + col + ") = d.M(" + col + ", " + idx(k) + ") = " + F.c[k].str() + ";");
          c.line("d.M(" + idx(3 + k) + ", " + col + ") = d.M(" + col + ", " + idx(3 + k) + ") = " + N.c[k].str() + ";");
        } else if (centroidal) {
          c.line("d.Ag(" + idx(k) + ", " + col + ") = " + F.c[k].str() + ";");
          c.line("d.Ag(" + idx(3 + k) + ", " + col + ") = " + N.c[k].str() + ";");
        }
      }
      return;
    }
    const int vp = m.vOf(P);
    if (mass)
      c.line("d.M(" + idx(vp) + ", " + col + ") = d.M(" + col + ", " + idx(vp) + ") = " + sdot(P, F, N).str() + ";");
    if (blocks)
      for (int k = 0; k < 3; ++k) {
        c.line(store + idx(k) + ", " + col + ") = " + F.c[k].str() + ";");
        c.line(store + idx(3 + k) + ", " + col + ") = " + N.c[k].str() + ";");
      }
  };
  // Column i of M right after composite i: F = Ic_i S_i carried to the root (F = X^T F),
  // M_ji = S_j^T F. Emitted inside the composite recursion so that only the pending composites
  // are live, not all of them (G1: 270 values) until a separate column loop.
  auto column = [&](int i) {
    const std::string nm = bname(m, i);
    const Joint& J = m.joints[m.bodies[i].joint];
    const int vi = J.v;
    const Ex mc = Ex::num(m.bodies[i].subtree_mass);
    // Ic S = [m Sv - hc x Sw; hc x Sv + Ic Sw]
    V F = declV(c, "LF_" + nm + "_" + idx(i), vsub(vscale(X[i].Sv, mc), vcross(hc[i], X[i].Sw)));
    V N = declV(c, "LN_" + nm + "_" + idx(i), vadd(vcross(hc[i], X[i].Sv), smul(Ic[i], X[i].Sw)));
    if (mass) {
      Ex d = sdot(i, F, N);
      if (J.armature != 0) d = add(d, Ex::num(J.armature));
      c.line("d.M(" + idx(vi) + ", " + idx(vi) + ") = " + d.str() + ";");
    }
    for (int j = i; j > 0; j = m.bodies[j].parent) {
      if (m.bodies[j].parent == 0 && !m.floating) break;
      step(j, idx(vi), nm + "_" + idx(m.bodies[j].parent), F, N);
      if (blocks) break;  // the later steps are descendantSteps' loops
    }
  };
  // The columns of body j's descendants, all in body j's axes once j's children are done, one
  // step towards the root: one loop per run of contiguous v indices.
  auto descendantSteps = [&](int j) {
    std::vector<int> cols;
    std::function<void(int)> collect = [&](int b) {
      for (int ch : m.bodies[b].children) {
        cols.push_back(m.vOf(ch));
        collect(ch);
      }
    };
    collect(j);
    std::sort(cols.begin(), cols.end());
    const std::string nm = bname(m, j);
    for (std::size_t r0 = 0; r0 < cols.size();) {
      std::size_t r1 = r0 + 1;
      while (r1 < cols.size() && cols[r1] == cols[r1 - 1] + 1) ++r1;
      c.rolledLoop(cols[r0], cols[r1 - 1] + 1, [&] {
        V F, N;
        for (int k = 0; k < 3; ++k) {
          F.c[k] = declS(c, "LcF_" + nm + "_" + "xyz"[k], Ex::sym(store + idx(k) + ", Lj)"));
          N.c[k] = declS(c, "LcN_" + nm + "_" + "xyz"[k], Ex::sym(store + idx(3 + k) + ", Lj)"));
        }
        step(j, "Lj", nm + "_c" + idx(m.bodies[j].parent), F, N);
      });
      r0 = r1;
    }
  };
  for (int b = nb - 1; b >= 0; --b) {
    const std::string nm = bname(m, b);
    Vec3 h;
    Mat3 I;
    bodyInertia(m.bodies[b], &h, &I);
    V H = vnum(h);
    SY In = snum(I);
    for (int ch : m.bodies[b].children) {
      const JointX& x = X[ch];
      const std::string cn = bname(m, ch);
      const Ex mc = Ex::num(m.bodies[ch].subtree_mass);
      const V hr = x.toParent(c, "Lhr_" + cn, hc[ch]);
      const SY Ir = x.symToParent(c, "LIr_" + cn, Ic[ch]);
      const V& r = x.r;
      // shift the origin by r (parallel axis with the first moment): I' = I + 2 sym... see header
      SY S;
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        // diagonal: I_ii + 2 (h_j r_j + h_k r_k) + m (r_j^2 + r_k^2)
        Ex d = add(mul(Ex::num(2), add(mul(hr.c[j], r.c[j]), mul(hr.c[k], r.c[k]))),
                   mul(mc, add(mul(r.c[j], r.c[j]), mul(r.c[k], r.c[k]))));
        S.e[SY::slot(i, i)] = add(Ir.at(i, i), d);
        // off-diagonal (j, k): I_jk - (h_j r_k + h_k r_j) - m r_j r_k
        Ex od = add(add(mul(hr.c[j], r.c[k]), mul(hr.c[k], r.c[j])), mul(mc, mul(r.c[j], r.c[k])));
        S.e[SY::slot(j, k)] = sub(Ir.at(j, k), od);
      }
      H = vadd(H, vadd(hr, vscale(r, mc)));
      for (int k = 0; k < 6; ++k) In.e[k] = add(In.e[k], S.e[k]);
    }
    hc[b] = declV(c, "Lhc_" + nm, H);
    Ic[b] = declSym(c, "LIc_" + nm, In);
    if (b > 0) column(b);
    if (b > 0 && blocks) descendantSteps(b);
    if (o.gravity) gravityAt(b);
  }
  if (mass && m.floating) {
    c.comment("base block: the whole robot's composite inertia about the base origin, base axes");
    const V& h = hc[0];
    const std::string M = lit(m.total_mass);
    c.line("d.M(0, 0) = d.M(1, 1) = d.M(2, 2) = " + M + ";");
    c.line("d.M(0, 1) = d.M(0, 2) = d.M(1, 0) = d.M(1, 2) = d.M(2, 0) = d.M(2, 1) = S(0);");
    // M(0:3, 3:6) = [-h]x, M(3:6, 0:3) = [h]x
    auto put = [&](int r, int col, const Ex& e) {
      c.line("d.M(" + idx(r) + ", " + idx(col) + ") = d.M(" + idx(col) + ", " + idx(r) + ") = " + e.str() + ";");
    };
    put(0, 3, Ex::num(0));
    put(1, 4, Ex::num(0));
    put(2, 5, Ex::num(0));
    put(0, 4, h.c[2]);
    put(0, 5, neg(h.c[1]));
    put(1, 3, neg(h.c[2]));
    put(1, 5, h.c[0]);
    put(2, 3, h.c[1]);
    put(2, 4, neg(h.c[0]));
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) put(3 + i, 3 + j, Ic[0].at(i, j));
  }
  if (centroidal) {
    // M[0:6, :] v is the whole robot's momentum [l; k_B] in base axes, k_B about the base origin
    // (v_B, w_B in base axes). In the centroidal frame G (CoM origin, World axes):
    // l_G = R_WB l, k_G = R_WB (k_B - c_B x l), c_B = hc_root / m the CoM in base coordinates.
    c.comment("Ag columns: [R_WB F; R_WB (N - c_B x F)] for every column [F; N] of M[0:6, :]; com = p_WB + R_WB c_B");
    c.line("const Mat3<S> LR_WB = keel::spatial::rotationFromQuaternion<S>(q[3], q[4], q[5], q[6]);");
    const MX R = symMat("LR_WB");
    const V cB = declV(c, "LcB", vscale(hc[0], Ex::num(1.0 / m.total_mass)));
    for (int k = 0; k < 3; ++k) c.exported[std::string("LcB_") + "xyz"[k]] = cB.c[k].str();
    const V com = mmul(R, cB);
    for (int k = 0; k < 3; ++k) c.line("d.com[" + idx(k) + "] = " + add(Ex::sym("q[" + idx(k) + "]"), com.c[k]).str() + ";");
    const Ex inv_m = Ex::num(1.0 / m.total_mass);
    auto agColumn = [&](const std::string& col, const V& F, const V& N) {
      // Declared before the stores: F and N may be read from d.Ag(:, col) itself.
      const V lin = declV(c, "Llc_" + col, mmul(R, F));
      const V t = declV(c, "Lkc_" + col, vsub(N, vcross(cB, F)));
      const V ang = mmul(R, t);
      for (int k = 0; k < 3; ++k) {
        c.line("d.Ag(" + idx(k) + ", " + col + ") = " + lin.c[k].str() + ";");
        c.line("d.Ag(" + idx(3 + k) + ", " + col + ") = " + ang.c[k].str() + ";");
        if (o.com_jacobian) c.line("d.Jcom(" + idx(k) + ", " + col + ") = " + mul(inv_m, lin.c[k]).str() + ";");
      }
    };
    for (int k = 0; k < 3; ++k) {
      Vec3 e = Vec3::Zero();
      e[k] = 1;
      // base linear velocity e_k: [m e_k; h x e_k]; base angular velocity e_k: [e_k x h; Ic e_k]
      agColumn(idx(k), vnum(m.total_mass * e), vcross(hc[0], vnum(e)));
      agColumn(idx(3 + k), vcross(vnum(e), hc[0]), smul(Ic[0], vnum(e)));
    }
    // Every joint column's [F; N] waits in memory (the walk above stores it at the root: d.M's
    // base rows, or d.Ag itself; a floating base's walks all reach the root), so one loop body
    // does what nv - 6 written-out columns did, with the same operations per column (bitwise the
    // same), in ~0.3 kB of code instead of ~8 (G1): code footprint, not instruction count, bounds
    // the large functions (codegen/README.md).
    if (m.nv > 6) {
      c.line("for (int Lj = 6; Lj < " + idx(m.nv) + "; ++Lj) {");
      V F, N;
      c.indent = "    ";
      for (int k = 0; k < 3; ++k) {
        c.line("const S LjF_" + std::string(1, "xyz"[k]) + " = " + store + idx(k) + ", Lj);");
        c.line("const S LjN_" + std::string(1, "xyz"[k]) + " = " + store + idx(3 + k) + ", Lj);");
        F.c[k] = Ex::sym(std::string("LjF_") + "xyz"[k]);
        N.c[k] = Ex::sym(std::string("LjN_") + "xyz"[k]);
      }
      agColumn("Lj", F, N);
      c.indent = "  ";
      c.line("}");
    }
  }
}

}  // namespace keel::codegen
