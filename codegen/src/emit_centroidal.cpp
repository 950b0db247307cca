// Centroidal family (Orin & Goswami 2008/2013): the CoM, J_com, the centroidal momentum matrix
// A_g (its joint columns are the composite momenta Ic_j S_j of the CRBA, shifted to the CoM) and
// the drifts. In World axes with the base origin as reference point:
//   h_O = sum_i I_i v_i = sum_j (Ic_j S_j) v_j,         h_G = [l; k_O - c x l]
//   hdot_O at a = 0 = fc_root of the RNEA backward pass with bias accelerations,
//   and d/dt(c x l) = c x ldot because cdot x l = cdot x (m cdot) = 0.
#include "emit.hpp"

namespace keel::codegen {
namespace {
const char* V3 = "Vec3<S>";
const char* SY = "Sym3<S>";
std::string idx(int i) { return std::to_string(i); }
const double kG = 9.81;  // keel::kGravity (checked by a static_assert in the generated code)
}  // namespace

void emitCenterOfMass(Code& c) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  c.comment("---- centre of mass");
  c.def(V3, "cG", {c.scale("hc_" + r, lit(1.0 / m.total_mass))});
  const std::string s = Code::sum({c.ref("p_WB"), c.ref("cG")});
  c.line(s.empty() ? std::string("d.com.setZero();") : "keel::spatial::storeSeg(d.com, 0, " + s + ");");
}

void emitComJacobian(Code& c) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  const std::string inv = lit(1.0 / m.total_mass);
  c.comment("---- CoM Jacobian: J_com = A_g (linear rows) / m");
  if (m.floating) {
    c.line("keel::spatial::storeBlock(d.Jcom, 0, 0, R_" + r + ");");
    if (!c.isZero("cG"))
      for (int k = 0; k < 3; ++k)
        c.line("keel::spatial::storeCol(d.Jcom, 0, " + idx(3 + k) + ", R_" + r + ".col(" + idx(k) + ").cross(cG));");
  }
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const std::string n = bname(m, int(b));
    const int v = m.vOf(int(b));
    if (c.isZero("Ff_" + n)) continue;
    c.line("keel::spatial::storeCol(d.Jcom, 0, " + idx(v) + ", Ff_" + n + " * " + inv + ");");
  }
}

void emitComDrift(Code& c, bool gravity_in_accel) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  c.comment("---- CoM drift Jcom_dot v = (linear part of hdot at a = 0) / m");
  if (c.isZero("fc_" + r)) c.line("d.Jcom_dot_v.setZero();");
  else c.line("keel::spatial::storeSeg(d.Jcom_dot_v, 0, fc_" + r + " * " + lit(1.0 / m.total_mass) + ");");
  if (gravity_in_accel) c.line("d.Jcom_dot_v[2] -= S(keel::kGravity);");
}

void emitCentroidalMatrix(Code& c) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  c.comment("---- centroidal momentum matrix A_g = [Ff; Fn - c x Ff] per joint");
  if (m.floating) {
    // Base columns: Ic_0 blockdiag(R, R) shifted to the CoM = [m R, m (R e_k) x c; 0, I_G R].
    c.line("keel::spatial::storeBlock(d.Ag, 0, 0, R_" + r + " * " + lit(m.total_mass) + ");");
    if (!c.isZero("cG"))
      for (int k = 0; k < 3; ++k)
        c.line("keel::spatial::storeCol(d.Ag, 0, " + idx(3 + k) + ", R_" + r + ".col(" + idx(k) + ").cross(cG) * " +
               lit(m.total_mass) + ");");
    if (c.isZero("cG")) c.line(std::string("const ") + SY + " IG = Ic_" + r + ";");
    else c.line(std::string("const ") + SY + " IG = keel::spatial::shiftToCom(Ic_" + r + ", cG, hc_" + r + ");");
    c.line("keel::spatial::storeBlock(d.Ag, 3, 3, IG.matrix() * R_" + r + ");");
  }
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const std::string n = bname(m, int(b));
    const int v = m.vOf(int(b));
    if (!c.isZero("Ff_" + n)) c.line("keel::spatial::storeCol(d.Ag, 0, " + idx(v) + ", Ff_" + n + ");");
    const std::string ang = Code::sum({c.ref("Fn_" + n), c.cross("Ff_" + n, "cG")});
    if (!ang.empty()) c.line("keel::spatial::storeCol(d.Ag, 3, " + idx(v) + ", " + ang + ");");
  }
}

void emitCentroidalMomentumAndDrift(Code& c, bool gravity_in_accel) {
  const Model& m = c.model;
  const std::string r = bname(m, 0);
  c.comment("---- centroidal momentum h_g = A_g v (sum of body momenta) and drift Agdot v");
  std::vector<std::string> tl, tk;
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    tl.push_back(c.ref("l_" + bname(m, int(b))));
    tk.push_back(c.ref("k_" + bname(m, int(b))));
  }
  c.def(V3, "lG", tl);
  c.def(V3, "kO", tk);
  c.line(c.isZero("lG") ? std::string("d.hg.template head<3>().setZero();") : "keel::spatial::storeSeg(d.hg, 0, lG);");
  const std::string kg = Code::sum({c.ref("kO"), c.cross("lG", "cG")});
  c.line(kg.empty() ? std::string("d.hg.template tail<3>().setZero();") : "keel::spatial::storeSeg(d.hg, 3, " + kg + ");");
  // Root subtree force at a = 0 without gravity.
  c.line(std::string(V3) + " fb = " + (c.isZero("fc_" + r) ? std::string(V3) + "::Zero()" : "fc_" + r) + ";");
  c.line(std::string(V3) + " nb = " + (c.isZero("nc_" + r) ? std::string(V3) + "::Zero()" : "nc_" + r) + ";");
  if (gravity_in_accel) {
    c.line("fb.z() -= " + lit(m.total_mass * kG) + ";");
    if (!c.isZero("hc_" + r)) {
      c.line("nb.x() -= hc_" + r + ".y() * " + lit(kG) + ";");
      c.line("nb.y() += hc_" + r + ".x() * " + lit(kG) + ";");
    }
  }
  c.line("keel::spatial::storeSeg(d.Ag_dot_v, 0, fb);");
  c.line("keel::spatial::storeSeg(d.Ag_dot_v, 3, nb" + std::string(c.isZero("cG") ? "" : " + fb.cross(cG)") + ");");
}

}  // namespace keel::codegen
