// Mass family: body inertias about the base origin (World axes), composite inertias, and the
// mass matrix by the composite-rigid-body algorithm (Featherstone RBDA sec. 6.2, in World axes:
// M_ij = S_i^T Ic_j S_j for i an ancestor of j; every other pair is a structural zero).
#include "emit.hpp"

namespace keel::codegen {
namespace {
const char* V3 = "Vec3<S>";
const char* SY = "Sym3<S>";
std::string idx(int i) { return std::to_string(i); }
std::string mul(const Code& c, const std::string& A, const std::string& x) {
  if (c.isZero(A) || c.isZero(x)) return "";
  return A + " * " + x;
}
std::string neg(const std::string& s) { return s.empty() ? "" : "-" + s; }
}  // namespace

void emitBodyInertias(Code& c, bool rotational) {
  const Model& m = c.model;
  c.comment(rotational ? "---- body inertias: CoM c, first moment h = m c, inertia I about the base origin (World axes)"
                       : "---- body CoMs c and first moments h = m c (World axes, base origin)");
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const MassProperties& mp = m.bodies[b].mp;
    const std::string n = bname(m, int(b));
    if (!(mp.mass > 0)) {
      c.zeros.insert("h_" + n);
      c.zeros.insert("I_" + n);
      c.comment(n + ": massless");
      continue;
    }
    c.def(V3, "c_" + n, {c.ref("p_" + n), c.colComb("R_" + n, mp.com)});
    c.def(V3, "h_" + n, {c.scale("c_" + n, lit(mp.mass))});
    if (!rotational) continue;
    const Mat3& I = mp.I_c;
    const std::string Ic = std::string(SY) + "{" + lit(I(0, 0)) + ", " + lit(I(1, 1)) + ", " + lit(I(2, 2)) + ", " +
                           lit(I(0, 1)) + ", " + lit(I(0, 2)) + ", " + lit(I(1, 2)) + "}";
    const std::string rot = "keel::spatial::rotate(R_" + n + ", " + Ic + ")";
    if (c.isZero("c_" + n)) c.line(std::string("const ") + SY + " I_" + n + " = " + rot + ";");
    else c.line(std::string("const ") + SY + " I_" + n + " = keel::spatial::shiftFromCom(" + rot + ", c_" + n + ", h_" + n + ");");
  }
}

void emitComposites(Code& c, bool rotational) {
  const Model& m = c.model;
  c.comment("---- composite (subtree) first moments hc and inertias Ic; subtree masses are constants");
  for (int b = int(m.bodies.size()) - 1; b >= 0; --b) {
    const std::string n = bname(m, b);
    std::vector<std::string> th{c.ref("h_" + n)}, tI{c.ref("I_" + n)};
    for (int ch : m.bodies[b].children) {
      th.push_back(c.ref("hc_" + bname(m, ch)));
      tI.push_back(c.ref("Ic_" + bname(m, ch)));
    }
    c.def(V3, "hc_" + n, th);
    if (rotational) c.def(SY, "Ic_" + n, tI);
  }
}

void emitCrbaForces(Code& c, bool angular) {
  const Model& m = c.model;
  c.comment("---- F = Ic S per joint: [Ff; Fn] = [mc Sv - hc x Sw; hc x Sv + Ic Sw]");
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const std::string n = bname(m, int(b));
    const std::string mc = lit(m.bodies[b].subtree_mass);
    c.def(V3, "Ff_" + n, {c.scale(svName(m, int(b)), mc), neg(c.cross("hc_" + n, swName(m, int(b))))});
    if (angular) c.def(V3, "Fn_" + n, {c.cross("hc_" + n, svName(m, int(b))), mul(c, "Ic_" + n, swName(m, int(b)))});
  }
}

void emitMassMatrix(Code& c) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  c.comment("---- mass matrix M (CRBA), armature on the joint diagonal");
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const std::string n = bname(m, int(b));
    const Joint& J = m.joints[m.bodies[b].joint];
    const int vb = J.v;
    for (int a = int(b); a > 0; a = m.bodies[a].parent) {
      const std::string an = bname(m, a);
      const int va = m.vOf(a);
      std::vector<std::string> t{c.dot(svName(m, a), "Ff_" + n), c.dot(swName(m, a), "Fn_" + n)};
      if (a == int(b) && J.armature != 0) t.push_back(lit(J.armature));
      const std::string s = Code::sum(t);
      c.line("d.M(" + idx(va) + ", " + idx(vb) + ") = " + (s.empty() ? "S(0)" : s) + ";");
      if (va != vb) c.line("d.M(" + idx(vb) + ", " + idx(va) + ") = d.M(" + idx(va) + ", " + idx(vb) + ");");
    }
    if (m.floating) {
      // Base rows: S_base^T F with S_base = blockdiag(R_WB, R_WB) (body-frame base velocity).
      c.line("keel::spatial::storeCol(d.M, 0, " + idx(vb) + ", keel::spatial::tmul(R_" + r + ", Ff_" + n + "));");
      c.line("keel::spatial::storeCol(d.M, 3, " + idx(vb) + ", keel::spatial::tmul(R_" + r + ", Fn_" + n + "));");
      c.line("d.M.template block<1, 6>(" + idx(vb) + ", 0) = d.M.template block<6, 1>(0, " + idx(vb) + ").transpose();");
    }
  }
  if (m.floating) {
    c.comment("base block: the whole robot's composite inertia about the base origin, in base axes");
    c.line("{");
    c.line(std::string("const ") + V3 + " hB = keel::spatial::tmul(R_" + r + ", hc_" + r + ");");
    c.line(std::string("const ") + SY + " IB = keel::spatial::rotateTranspose(R_" + r + ", Ic_" + r + ");");
    c.line("d.M(0, 0) = d.M(1, 1) = d.M(2, 2) = " + lit(m.total_mass) + ";");
    c.line("keel::spatial::storeBlock(d.M, 0, 3, keel::spatial::skew3(-hB));");
    c.line("keel::spatial::storeBlock(d.M, 3, 0, keel::spatial::skew3(hB));");
    c.line("keel::spatial::storeBlock(d.M, 3, 3, IB.matrix());");
    c.line("}");
  }
}

}  // namespace keel::codegen
