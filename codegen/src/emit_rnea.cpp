// RNEA family (Featherstone RBDA sec. 5.3, World axes): body forces f = I a + v x* I v, the
// backward pass fc_parent += fc_child, joint forces tau = S^T fc, and gravity from composite
// first moments (g_j = S_j^T Ic_j a_g, a_g = [0 0 g; 0 0 0]).
#include "emit.hpp"

namespace keel::codegen {
namespace {
const char* V3 = "Vec3<S>";
std::string idx(int i) { return std::to_string(i); }
std::string mul(const Code& c, const std::string& A, const std::string& x) {
  if (c.isZero(A) || c.isZero(x)) return "";
  return A + " * " + x;
}
std::string neg(const std::string& s) { return s.empty() ? "" : "-" + s; }
}  // namespace

void emitBodyForces(Code& c, bool angular) {
  const Model& m = c.model;
  c.comment("---- body momenta [l; k] = I v and forces [f; n] = I a + v x* (I v)");
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const std::string n = bname(m, int(b));
    const double mass = m.bodies[b].mp.mass;
    if (!(mass > 0)) {
      for (const char* p : {"l_", "k_", "f_", "n_"}) c.zeros.insert(p + n);
      continue;
    }
    const std::string M = lit(mass);
    c.def(V3, "l_" + n, {c.scale("v_" + n, M), neg(c.cross("h_" + n, "w_" + n))});
    c.def(V3, "f_" + n, {c.scale("a_" + n, M), neg(c.cross("h_" + n, "al_" + n)), c.cross("w_" + n, "l_" + n)});
    if (!angular) continue;
    c.def(V3, "k_" + n, {c.cross("h_" + n, "v_" + n), mul(c, "I_" + n, "w_" + n)});
    c.def(V3, "n_" + n, {c.cross("h_" + n, "a_" + n), mul(c, "I_" + n, "al_" + n), c.cross("w_" + n, "k_" + n),
                         c.cross("v_" + n, "l_" + n)});
  }
}

void emitBackwardPass(Code& c, bool angular) {
  const Model& m = c.model;
  c.comment("---- backward pass: subtree forces");
  for (int b = int(m.bodies.size()) - 1; b >= 0; --b) {
    const std::string n = bname(m, b);
    std::vector<std::string> tf{c.ref("f_" + n)}, tn{c.ref("n_" + n)};
    for (int ch : m.bodies[b].children) {
      tf.push_back(c.ref("fc_" + bname(m, ch)));
      tn.push_back(c.ref("nc_" + bname(m, ch)));
    }
    c.def(V3, "fc_" + n, tf);
    if (angular) c.def(V3, "nc_" + n, tn);
  }
}

void emitJointForces(Code& c, const std::string& out, bool add_armature_times_a) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  c.comment("---- generalised forces " + out + " = S^T fc");
  if (m.floating) {
    c.line(c.isZero("fc_" + r) ? out + ".template head<3>().setZero();"
                               : "keel::spatial::storeSeg(" + out + ", 0, keel::spatial::tmul(R_" + r + ", fc_" + r + "));");
    c.line(c.isZero("nc_" + r) ? out + ".template segment<3>(3).setZero();"
                               : "keel::spatial::storeSeg(" + out + ", 3, keel::spatial::tmul(R_" + r + ", nc_" + r + "));");
  }
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const std::string n = bname(m, int(b));
    const Joint& J = m.joints[m.bodies[b].joint];
    std::vector<std::string> t{c.dot(svName(m, int(b)), "fc_" + n), c.dot(swName(m, int(b)), "nc_" + n)};
    if (add_armature_times_a && J.armature != 0) t.push_back(lit(J.armature) + " * qdd_" + J.name);
    const std::string s = Code::sum(t);
    c.line(out + "[" + idx(J.v) + "] = " + (s.empty() ? "S(0)" : s) + ";");
  }
}

void emitGravity(Code& c) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  const double G = 9.81;  // keel::kGravity (a static_assert in the generated code checks it)
  c.comment("---- gravity g = S^T [mc g e_z; hc x g e_z] (composite first moments)");
  if (m.floating) {
    c.line("keel::spatial::storeSeg(d.g, 0, R_" + r + ".row(2) * " + lit(m.total_mass * G) + ");");
    if (c.isZero("hc_" + r)) c.line("d.g.template segment<3>(3).setZero();");
    else c.line("keel::spatial::storeSeg(d.g, 3, keel::spatial::tmul(R_" + r + ", " + V3 + "{{hc_" + r + ".y() * " + lit(G) +
                ", -hc_" + r + ".x() * " + lit(G) + ", S(0)}}));");
  }
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const std::string n = bname(m, int(b));
    const Joint& J = m.joints[m.bodies[b].joint];
    std::vector<std::string> t;
    const std::string sv = svName(m, int(b)), sw = swName(m, int(b));
    if (!c.isZero(sv)) t.push_back(sv + ".z() * " + lit(m.bodies[b].subtree_mass * G));
    if (!c.isZero(sw) && !c.isZero("hc_" + n))
      t.push_back("(" + sw + ".x() * hc_" + n + ".y() - " + sw + ".y() * hc_" + n + ".x()) * " + lit(G));
    const std::string s = Code::sum(t);
    c.line("d.g[" + idx(J.v) + "] = " + (s.empty() ? "S(0)" : s) + ";");
  }
}

}  // namespace keel::codegen
