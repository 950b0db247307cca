// Kinematics family: placements of every body (sin/cos once per joint, axis-aligned joint
// rotations as 2-column updates), link and operational frames, motion subspaces, frame
// Jacobians (LOCAL_WORLD_ALIGNED), velocities, bias accelerations and frame drifts J̇·v.
// Reference: Featherstone, Rigid Body Dynamics Algorithms (2008), ch. 4 (kinematics) and ch. 5
// (RNEA forward pass, eq. 5.7-5.9, written here in World axes so S is constant per tick).
#include "emit.hpp"

namespace keel::codegen {
namespace {

const char* V3 = "Vec3<S>";
const char* M3 = "Mat3<S>";

std::string idx(int i) { return std::to_string(i); }

bool isIdentity(const Mat3& R) { return R == Mat3::Identity(); }

std::string jointKind(const Joint& J) {
  std::string t = J.type == JointType::Prismatic ? "prismatic" : (J.type == JointType::Continuous ? "continuous" : "revolute");
  if (J.axis_index >= 0) {
    t += std::string(" about ") + (J.axis_sign > 0 ? "+" : "-") + "xyz"[J.axis_index];
  } else {
    t += " about (" + dbl(J.axis[0]) + ", " + dbl(J.axis[1]) + ", " + dbl(J.axis[2]) + ")";
  }
  return t;
}

}  // namespace

void emitJointSinCos(Code& c, const std::string& array) {
  // At the top of a function, not between the links: a call in the middle of the recursion
  // would spill and reload every vector register live across it (all are caller-saved on SysV
  // x86-64; AAPCS64 keeps only the low halves of v8-v15). Hoisted, only the SinCos pairs are live
  // (G1, keel_dynamics_bench: rnea 1.15 -> 0.89 us, nonLinearEffects 1.14 -> 0.86).
  // One call for every joint, not one keel::math::sinCos per joint: that function is inline
  // (basic operations only, for bitwise equality across targets) and ~540 bytes of code, so
  // written out per joint it was 15.6 kB of the G1's 24.6 kB kinematics pass, repeated in every
  // pass that computes its own. keel::math::sinCosArray computes four joints at a time where the
  // target has SIMD registers (bitwise the same numbers as sinCos; G1, 29 joints, AVX2: 273 ->
  // 125 ns), a plain loop elsewhere. A prismatic joint's entry is computed and never read
  // (every joint has one q and one v, q index = v index + nq - nv), which keeps it one call.
  const Model& m = c.model;
  const int first = m.floating ? 6 : 0;
  c.line("SinCos<S> " + array + "[" + idx(m.nv) + "];");
  if (m.nv == first) return;
  c.line("keel::math::sinCosArray<" + idx(m.nv - first) + ">(&q[" + idx(first + m.nq - m.nv) + "], &" + array +
         "[" + idx(first) + "]);");
}

void emitKinematics(Code& c) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  c.comment("---- kinematics: R_<body> = R_W<body>, p_<body> = p_Base<body>_W");
  if (m.floating) {
    c.line(std::string("const ") + V3 + " p_WB{{q[0], q[1], q[2]}};");
    c.line(std::string("const ") + M3 + " R_" + r + " = keel::spatial::rotationFromQuaternion<S>(q[3], q[4], q[5], q[6]);");
  } else {
    c.zeros.insert("p_WB");
    c.line(std::string("const ") + M3 + " R_" + r + " = " + M3 + "::Identity();");
  }
  c.zeros.insert("p_" + r);
  emitJointSinCos(c, "sc");
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const Body& B = m.bodies[b];
    const Joint& J = m.joints[B.joint];
    const std::string n = bname(m, int(b)), P = bname(m, B.parent), jn = J.name;
    c.comment(jn + " (" + jointKind(J) + "): " + P + " -> " + n);
    std::string T = "R_" + P;
    if (!isIdentity(B.X_PJ.R)) {
      T = "T_" + n;
      c.line(std::string(M3) + " " + T + ";");
      for (int k = 0; k < 3; ++k)
        c.line(T + ".col(" + idx(k) + ") = " + c.colComb("R_" + P, B.X_PJ.R.col(k)) + ";");
    }
    const std::string qi = "q[" + idx(J.q) + "]";
    if (J.type == JointType::Prismatic) {
      c.line(std::string("const ") + M3 + " R_" + n + " = " + T + ";");
      c.def(V3, "p_" + n, {c.ref("p_" + P), c.colComb("R_" + P, B.X_PJ.p), c.scale(c.colComb(T, J.axis), qi)});
      continue;
    }
    const std::string cq = atV(m, "sc", int(b)) + ".c", sq = atV(m, "sc", int(b)) + ".s";
    const std::string R = "R_" + n;
    if (J.axis_index >= 0) {
      const int k = J.axis_index, i = (k + 1) % 3, j = (k + 2) % 3;
      const std::string Ti = T + ".col(" + idx(i) + ")", Tj = T + ".col(" + idx(j) + ")";
      const std::string plus = J.axis_sign > 0 ? " + " : " - ", minus = J.axis_sign > 0 ? " - " : " + ";
      c.line(std::string(M3) + " " + R + ";");
      c.line(R + ".col(" + idx(k) + ") = " + T + ".col(" + idx(k) + ");");
      c.line(R + ".col(" + idx(i) + ") = " + Ti + " * " + cq + plus + Tj + " * " + sq + ";");
      c.line(R + ".col(" + idx(j) + ") = " + Tj + " * " + cq + minus + Ti + " * " + sq + ";");
    } else {
      // Rodrigues: R(q) = 1 + sin q [a]x + (1 - cos q) [a]x^2 (constant axis a).
      Mat3 K;
      K << 0, -J.axis.z(), J.axis.y(), J.axis.z(), 0, -J.axis.x(), -J.axis.y(), J.axis.x(), 0;
      const Mat3 K2 = K * K;
      c.line("const S vq_" + jn + " = S(1) - " + cq + ";");
      std::string init;
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) {
          std::vector<std::string> t;
          if (row == col) t.push_back("S(1)");
          if (K(row, col) != 0) t.push_back(sq + " * " + lit(K(row, col)));
          if (K2(row, col) != 0) t.push_back("vq_" + jn + " * " + lit(K2(row, col)));
          const std::string s = Code::sum(t);
          init += (init.empty() ? "" : ", ") + (s.empty() ? std::string("S(0)") : s);
        }
      c.line(std::string("const ") + M3 + " Rq_" + n + " = " + M3 + "::fromRows(" + init + ");");
      c.line(std::string("const ") + M3 + " " + R + " = " + T + " * Rq_" + n + ";");
    }
    c.def(V3, "p_" + n, {c.ref("p_" + P), c.colComb("R_" + P, B.X_PJ.p)});
  }
}

namespace {
/// Rout/pout = the World placement of pose X on body `body` (R_WB R_BX, p_WB + p_B + R_B X.p).
void emitPlacement(Code& c, const std::string& Rout, const std::string& pout, int body, const Pose& X) {
  const std::string b = bname(c.model, body);
  if (isIdentity(X.R)) {
    c.line("keel::spatial::storeBlock(" + Rout + ", 0, 0, R_" + b + ");");
  } else {
    for (int k = 0; k < 3; ++k)
      c.line("keel::spatial::storeCol(" + Rout + ", 0, " + idx(k) + ", " + c.colComb("R_" + b, X.R.col(k)) + ");");
  }
  const std::string s = Code::sum({c.ref("p_WB"), c.ref("p_" + b), c.colComb("R_" + b, X.p)});
  c.line(s.empty() ? pout + ".setZero();" : "keel::spatial::storeSeg(" + pout + ", 0, " + s + ");");
}
}  // namespace

void emitFrameOutput(Code& c, const OpFrame& f) {
  const Model& m = c.model;
  emitPlacement(c, "d.R_WF[OpFrame::" + f.name + "]", "d.p_WF[OpFrame::" + f.name + "]", f.body, f.X_BF);
  c.def(V3, "pF_" + f.name, {c.ref("p_" + bname(m, f.body)), c.colComb("R_" + bname(m, f.body), f.X_BF.p)});
}

void emitLinkAndFrameOutputs(Code& c, bool links) {
  const Model& m = c.model;
  c.comment(links ? "---- link and operational frame placements (World)" : "---- operational frame placements (World)");
  if (links)
    for (std::size_t l = 0; l < m.links.size(); ++l)
      emitPlacement(c, "d.R_WL[Link::" + m.links[l].name + "]", "d.p_WL[Link::" + m.links[l].name + "]", m.links[l].body,
                    m.links[l].X_BL);
  for (const OpFrame& f : m.frames) emitFrameOutput(c, f);
}

void emitMotionSubspaces(Code& c) {
  const Model& m = c.model;
  c.comment("---- motion subspaces S = [Sv; Sw] (World axes, at the base origin), indexed by the joint's");
  c.comment("velocity index (joint order of the model header; a prismatic joint's Sw is zero, never read)");
  c.line(std::string(V3) + " Sw[" + idx(m.nv) + "];");
  c.line(std::string(V3) + " Sv[" + idx(m.nv) + "];");
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const Joint& J = m.joints[m.bodies[b].joint];
    const std::string n = bname(m, int(b)), sw = swName(m, int(b)), sv = svName(m, int(b));
    if (J.type == JointType::Prismatic) {
      c.assign(sv, {c.colComb("R_" + n, J.axis)});
      c.zeros.insert(sw);
    } else {
      c.assign(sw, {c.colComb("R_" + n, J.axis)});
      c.assign(sv, {c.cross("p_" + n, sw)});
    }
  }
}

void emitFrameJacobian(Code& c, const OpFrame& f) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  const std::string J = "d.J[OpFrame::" + f.name + "]", pF = "pF_" + f.name;
  if (m.floating) {
    // pdot_F = R v_B + (R w_B) x (p_F - p_B)
    c.line("keel::spatial::storeBlock(" + J + ", 0, 0, R_" + r + ");");
    if (!c.isZero(pF))
      for (int k = 0; k < 3; ++k)
        c.line("keel::spatial::storeCol(" + J + ", 0, " + idx(3 + k) + ", R_" + r + ".col(" + idx(k) + ").cross(" + pF + "));");
    c.line("keel::spatial::storeBlock(" + J + ", 3, 3, R_" + r + ");");
  }
  // Column v of an ancestor joint: [Sv + Sw x p_F; Sw]. A run of ancestors with consecutive
  // velocity indices and the same zero pattern (revolute or prismatic) is one rolled loop over
  // Sw[v], Sv[v]: the same operations per column as written out (bitwise the same J), in a
  // fraction of the code (a leg's six columns: one loop body).
  std::vector<int> chain;  // ancestor bodies, root-most first
  for (int a = f.body; a > 0; a = m.bodies[a].parent) chain.insert(chain.begin(), a);
  auto pattern = [&](int a) { return 2 * int(c.isZero(svName(m, a))) + int(c.isZero(swName(m, a))); };
  auto emitColumn = [&](const std::string& sv, const std::string& sw, const std::string& col) {
    const std::string lin = Code::sum({c.ref(sv), c.cross(sw, pF)});
    if (!lin.empty()) c.line("keel::spatial::storeCol(" + J + ", 0, " + col + ", " + lin + ");");
    if (!c.isZero(sw)) c.line("keel::spatial::storeCol(" + J + ", 3, " + col + ", " + sw + ");");
  };
  for (std::size_t r0 = 0; r0 < chain.size();) {
    std::size_t r1 = r0 + 1;
    while (r1 < chain.size() && m.vOf(chain[r1]) == m.vOf(chain[r1 - 1]) + 1 && pattern(chain[r1]) == pattern(chain[r0])) ++r1;
    if (r1 - r0 == 1) {
      emitColumn(svName(m, chain[r0]), swName(m, chain[r0]), idx(m.vOf(chain[r0])));
    } else {
      // the run's zero pattern on the loop index's names
      const bool zv = c.isZero(svName(m, chain[r0])), zw = c.isZero(swName(m, chain[r0]));
      if (zv) c.zeros.insert("Sv[Lj]");
      if (zw) c.zeros.insert("Sw[Lj]");
      c.rolledLoop(m.vOf(chain[r0]), m.vOf(chain[r1 - 1]) + 1, [&] { emitColumn("Sv[Lj]", "Sw[Lj]", "Lj"); });
      c.zeros.erase("Sv[Lj]");
      c.zeros.erase("Sw[Lj]");
    }
    r0 = r1;
  }
}

void emitFrameJacobians(Code& c) {
  c.comment("---- frame Jacobians, LOCAL_WORLD_ALIGNED: [pdot_WF_W; w_WF_W] = J v");
  for (const OpFrame& f : c.model.frames) emitFrameJacobian(c, f);
}

void emitVelocities(Code& c) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  c.comment("---- spatial velocities [v (at the base origin); w], World axes (RNEA forward pass)");
  if (m.floating) {
    c.line(std::string("const ") + V3 + " v_" + r + " = R_" + r + " * " + V3 + "{{v[0], v[1], v[2]}};");
    c.line(std::string("const ") + V3 + " w_" + r + " = R_" + r + " * " + V3 + "{{v[3], v[4], v[5]}};");
  } else {
    c.zeros.insert("v_" + r);
    c.zeros.insert("w_" + r);
  }
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const Body& B = m.bodies[b];
    const Joint& J = m.joints[B.joint];
    const std::string n = bname(m, int(b)), P = bname(m, B.parent);
    const std::string qd = "qd_" + J.name;
    c.line("const S " + qd + " = v[" + idx(J.v) + "];");
    c.def(V3, "wJ_" + n, {c.scale(swName(m, int(b)), qd)});
    c.def(V3, "vJ_" + n, {c.scale(svName(m, int(b)), qd)});
    c.def(V3, "w_" + n, {c.ref("w_" + P), c.ref("wJ_" + n)});
    c.def(V3, "v_" + n, {c.ref("v_" + P), c.ref("vJ_" + n)});
  }
}

void emitAccelerations(Code& c, AccelMode mode) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  c.comment(mode == AccelMode::Full ? "---- spatial accelerations (a_0 = -gravity + base acceleration)"
            : mode == AccelMode::BiasWithGravity ? "---- bias accelerations with the gravity offset a_0 = -g (a = 0)"
                                                 : "---- bias accelerations (a = 0, no gravity)");
  const std::string g = "S(keel::kGravity)";
  if (mode == AccelMode::Bias) {
    c.zeros.insert("a_" + r);
    c.zeros.insert("al_" + r);
  } else if (mode == AccelMode::BiasWithGravity || !m.floating) {
    c.line(std::string("const ") + V3 + " a_" + r + "{{S(0), S(0), " + g + "}};");
    c.zeros.insert("al_" + r);
  } else {
    c.line(std::string(V3) + " a_" + r + " = R_" + r + " * " + V3 + "{{a[0], a[1], a[2]}};");
    c.line("a_" + r + ".z() += " + g + ";");
    c.line(std::string("const ") + V3 + " al_" + r + " = R_" + r + " * " + V3 + "{{a[3], a[4], a[5]}};");
  }
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const Body& B = m.bodies[b];
    const Joint& J = m.joints[B.joint];
    const std::string n = bname(m, int(b)), P = bname(m, B.parent);
    std::string sv, sw;
    if (mode == AccelMode::Full) {
      const std::string qdd = "qdd_" + J.name;
      c.line("const S " + qdd + " = a[" + idx(J.v) + "];");
      sv = c.scale(svName(m, int(b)), qdd);
      sw = c.scale(swName(m, int(b)), qdd);
    }
    // a_i = a_p + S qdd + v_p x (S qd)   (World axes: Sdot qd = v x S qd)
    c.def(V3, "a_" + n, {c.ref("a_" + P), sv, c.cross("w_" + P, "vJ_" + n), c.cross("v_" + P, "wJ_" + n)});
    c.def(V3, "al_" + n, {c.ref("al_" + P), sw, c.cross("w_" + P, "wJ_" + n)});
  }
}

void emitFrameDrift(Code& c, const OpFrame& f, bool gravity_in_accel) {
  const Model& m = c.model;
  const std::string b = bname(m, f.body), pF = "pF_" + f.name, out = "d.Jdot_v[OpFrame::" + f.name + "]";
  // pddot = a + al x p + w x (v + w x p)   (Featherstone RBDA eq. 2.47, spatial -> classical)
  c.def(V3, "pd_" + f.name, {c.ref("v_" + b), c.cross("w_" + b, pF)});
  const std::string lin = Code::sum({c.ref("a_" + b), c.cross("al_" + b, pF), c.cross("w_" + b, "pd_" + f.name)});
  c.line(lin.empty() ? out + ".template head<3>().setZero();" : "keel::spatial::storeSeg(" + out + ", 0, " + lin + ");");
  if (gravity_in_accel) c.line(out + "[2] -= S(keel::kGravity);");
  c.line(c.isZero("al_" + b) ? out + ".template tail<3>().setZero();" : "keel::spatial::storeSeg(" + out + ", 3, al_" + b + ");");
}

void emitFrameDrifts(Code& c, bool gravity_in_accel) {
  c.comment("---- frame drifts Jdot v (classical acceleration of the frame origin at a = 0, World)");
  for (const OpFrame& f : c.model.frames) emitFrameDrift(c, f, gravity_in_accel);
}

}  // namespace keel::codegen
