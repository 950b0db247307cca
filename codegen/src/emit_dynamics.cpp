// <robot>_dynamics.hpp/.cpp: the per-tick workspace Data<S> and the public functions, each
// composed from the passes of the emitter families.
#include <cctype>
#include <sstream>

#include "emit.hpp"

namespace keel::codegen {
namespace {

struct Fn {
  std::string name, doc, params;  // params after "Data<S>& d"
  std::string body;
};

/// Dead-code elimination on the emitted body: a local that no later statement reads is dropped
/// together with the statements that only write it (e.g. "X.col(1) = ...;").
std::string eliminateDeadLocals(const std::string& body) {
  std::vector<std::string> lines;
  {
    std::istringstream in(body);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto declared = [](const std::string& l) -> std::string {
    std::string t = l;
    const auto b = t.find_first_not_of(' ');
    if (b == std::string::npos) return "";
    t = t.substr(b);
    if (t.rfind("//", 0) == 0 || t.rfind("d.", 0) == 0 || t.rfind("tau", 0) == 0 || t[0] == '{' || t[0] == '}') return "";
    if (t.rfind("const ", 0) == 0) t = t.substr(6);
    // TYPE NAME ...  (TYPE has no spaces: S, Vec3<S>, Mat3<S>, Sym3<S>)
    const auto sp = t.find(' ');
    if (sp == std::string::npos) return "";
    const std::string type = t.substr(0, sp);
    if (type != "S" && type != "Vec3<S>" && type != "Mat3<S>" && type != "Sym3<S>") return "";
    std::string rest = t.substr(sp + 1);
    std::size_t e = 0;
    while (e < rest.size() && (std::isalnum(static_cast<unsigned char>(rest[e])) || rest[e] == '_')) ++e;
    return rest.substr(0, e);
  };
  auto writes = [](const std::string& l, const std::string& n) {
    const auto b = l.find_first_not_of(' ');
    return b != std::string::npos && l.compare(b, n.size() + 1, n + ".") == 0;
  };
  auto uses = [](const std::string& l, const std::string& n) {
    std::size_t pos = 0;
    while ((pos = l.find(n, pos)) != std::string::npos) {
      const bool left = pos == 0 || !(std::isalnum(static_cast<unsigned char>(l[pos - 1])) || l[pos - 1] == '_');
      const std::size_t r = pos + n.size();
      const bool right = r >= l.size() || !(std::isalnum(static_cast<unsigned char>(l[r])) || l[r] == '_');
      if (left && right) return true;
      pos = r;
    }
    return false;
  };
  std::vector<bool> alive(lines.size(), true);
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (!alive[i]) continue;
      const std::string n = declared(lines[i]);
      if (n.empty()) continue;
      bool used = false;
      std::vector<std::size_t> own;
      for (std::size_t j = i + 1; j < lines.size() && !used; ++j) {
        if (!alive[j] || !uses(lines[j], n)) continue;
        if (writes(lines[j], n)) {
          // "X.col(0) = ... X ..." reading itself still only feeds X.
          own.push_back(j);
        } else {
          used = true;
        }
      }
      if (!used) {
        alive[i] = false;
        for (std::size_t j : own) alive[j] = false;
        changed = true;
      }
    }
  }
  std::string outs;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (alive[i]) outs += lines[i] + "\n";
  return outs;
}

std::string sig(const Fn& f) { return "void " + f.name + "(Data<S>& d" + f.params + ")"; }

const char* kQ = ", const ConfigVector<S>& q";
const char* kV = ", const TangentVector<S>& v";

std::vector<Fn> functions(const Model& m) {
  std::vector<Fn> fns;
  auto add = [&](const std::string& name, const std::string& doc, const std::string& params, auto build) {
    Code c(m);
    build(c);
    std::string body = eliminateDeadLocals(c.str());
    if (body.find("d.") == std::string::npos) body = "  (void)d;\n" + body;
    fns.push_back({name, doc, params, body});
  };
  add("forwardKinematics", "Placements of every link (R_WL, p_WL) and operational frame (R_WF, p_WF).",
      kQ, [](Code& c) {
        emitKinematics(c);
        emitLinkAndFrameOutputs(c);
      });
  add("frameJacobians", "Forward kinematics + J[f] (6 x kNv, LOCAL_WORLD_ALIGNED [lin; ang]).", kQ, [](Code& c) {
    emitKinematics(c);
    emitLinkAndFrameOutputs(c);
    emitMotionSubspaces(c);
    emitFrameJacobians(c);
  });
  add("frameJacobianDrifts", "Forward kinematics + Jdot_v[f] (6, classical acceleration at a = 0, World).",
      std::string(kQ) + kV, [](Code& c) {
        emitKinematics(c);
        emitLinkAndFrameOutputs(c);
        emitMotionSubspaces(c);
        emitVelocities(c);
        emitAccelerations(c, AccelMode::Bias);
        emitFrameDrifts(c, false);
      });
  add("crba", "M (kNv x kNv, full symmetric, armature on the joint diagonal) by CRBA.", kQ, [](Code& c) {
    emitKinematics(c);
    emitMotionSubspaces(c);
    emitBodyInertias(c, true);
    emitComposites(c, true);
    emitCrbaForces(c, true);
    emitMassMatrix(c);
  });
  add("nonLinearEffects", "nle = C(q, v) v + g(q) by RNEA at a = 0.", std::string(kQ) + kV, [](Code& c) {
    emitKinematics(c);
    emitMotionSubspaces(c);
    emitVelocities(c);
    emitAccelerations(c, AccelMode::BiasWithGravity);
    emitBodyInertias(c, true);
    emitBodyForces(c, true);
    emitBackwardPass(c, true);
    emitJointForces(c, "d.nle", false);
  });
  add("gravity", "g(q), the generalised gravity force.", kQ, [](Code& c) {
    emitKinematics(c);
    emitMotionSubspaces(c);
    emitBodyInertias(c, false);
    emitComposites(c, false);
    emitGravity(c);
  });
  add("rnea", "tau = M(q) a + C(q, v) v + g(q), armature included (RNEA).",
      std::string(kQ) + kV + ", const TangentVector<S>& a, TangentVector<S>& tau", [](Code& c) {
        emitKinematics(c);
        emitMotionSubspaces(c);
        emitVelocities(c);
        emitAccelerations(c, AccelMode::Full);
        emitBodyInertias(c, true);
        emitBodyForces(c, true);
        emitBackwardPass(c, true);
        emitJointForces(c, "tau", true);
      });
  add("centerOfMass", "com (World) and Jcom (3 x kNv).", kQ, [](Code& c) {
    emitKinematics(c);
    emitMotionSubspaces(c);
    emitBodyInertias(c, false);
    emitComposites(c, false);
    emitCrbaForces(c, false);
    emitCenterOfMass(c);
    emitComJacobian(c);
  });
  add("centerOfMassDrift", "Jcom_dot_v (3): CoM acceleration at a = 0.", std::string(kQ) + kV, [](Code& c) {
    emitKinematics(c);
    emitMotionSubspaces(c);
    emitVelocities(c);
    emitAccelerations(c, AccelMode::Bias);
    emitBodyInertias(c, false);
    emitBodyForces(c, false);
    emitBackwardPass(c, false);
    emitComDrift(c, false);
  });
  add("centroidalMomentum", "com, Ag (6 x kNv), hg = Ag v and Ag_dot_v (Orin & Goswami, [lin; ang about CoM], World).",
      std::string(kQ) + kV, [](Code& c) {
        emitKinematics(c);
        emitMotionSubspaces(c);
        emitBodyInertias(c, true);
        emitComposites(c, true);
        emitCrbaForces(c, true);
        emitCenterOfMass(c);
        emitCentroidalMatrix(c);
        emitVelocities(c);
        emitAccelerations(c, AccelMode::Bias);
        emitBodyForces(c, true);
        emitBackwardPass(c, true);
        emitCentroidalMomentumAndDrift(c, false);
      });
  add("update", "Everything a tick needs except rnea, computed once and shared: FK, J, Jdot_v, M, nle, g, com, Jcom, Jcom_dot_v, Ag, Ag_dot_v, hg.",
      std::string(kQ) + kV, [](Code& c) {
        emitKinematics(c);
        emitLinkAndFrameOutputs(c);
        emitMotionSubspaces(c);
        emitFrameJacobians(c);
        emitBodyInertias(c, true);
        emitComposites(c, true);
        emitCrbaForces(c, true);
        emitMassMatrix(c);
        emitGravity(c);
        emitCenterOfMass(c);
        emitComJacobian(c);
        emitCentroidalMatrix(c);
        emitVelocities(c);
        emitAccelerations(c, AccelMode::BiasWithGravity);
        emitFrameDrifts(c, true);
        emitBodyForces(c, true);
        emitBackwardPass(c, true);
        emitJointForces(c, "d.nle", false);
        emitComDrift(c, true);
        emitCentroidalMomentumAndDrift(c, true);
      });
  return fns;
}

}  // namespace

std::string emitDynamicsHeader(const Model& m) {
  std::ostringstream o;
  o << generatedBanner(m);
  o << "// Rigid-body dynamics of the " << m.name << " model: per-tick workspace and free functions.\n"
       "// Conventions: keel/conventions.hpp. API contract: codegen/README.md.\n"
       "#pragma once\n\n#include <Eigen/Core>\n\n#include \"" << m.name << "_model.hpp\"\n\nnamespace keel::" << m.name << " {\n\n";
  o << "/// Per-tick workspace: every output by value (no heap). The constructor zeroes everything;\n"
       "/// the structural zeros of M, J, Jcom and Ag (non-ancestor pairs) are never written again.\n"
       "template <typename S>\nstruct Data {\n  Data();\n";
  o << "  Eigen::Matrix<S, 3, 3> R_WL[kNumLinks];          ///< R_WL of every link\n";
  o << "  Eigen::Matrix<S, 3, 1> p_WL[kNumLinks];          ///< p_WL_W of every link [m]\n";
  o << "  Eigen::Matrix<S, 3, 3> R_WF[OpFrame::kCount];    ///< R_WF of every operational frame\n";
  o << "  Eigen::Matrix<S, 3, 1> p_WF[OpFrame::kCount];    ///< p_WF_W [m]\n";
  o << "  Eigen::Matrix<S, 6, kNv> J[OpFrame::kCount];     ///< [pdot_WF_W; w_WF_W] = J v\n";
  o << "  Eigen::Matrix<S, 6, 1> Jdot_v[OpFrame::kCount];  ///< [pddot_WF_W; wdot_WF_W] at a = 0\n";
  o << "  Eigen::Matrix<S, kNv, kNv> M;                    ///< mass matrix (armature included)\n";
  o << "  TangentVector<S> nle;                            ///< C(q, v) v + g(q)\n";
  o << "  TangentVector<S> g;                              ///< g(q)\n";
  o << "  Eigen::Matrix<S, 3, 1> com;                      ///< p_WCom_W [m]\n";
  o << "  Eigen::Matrix<S, 3, kNv> Jcom;                   ///< pdot_com = Jcom v\n";
  o << "  Eigen::Matrix<S, 3, 1> Jcom_dot_v;               ///< pddot_com at a = 0 [m/s^2]\n";
  o << "  Eigen::Matrix<S, 6, kNv> Ag;                     ///< h_G = Ag v, [linear; angular about CoM], World\n";
  o << "  Eigen::Matrix<S, 6, 1> Ag_dot_v;                 ///< hdot_G at a = 0\n";
  o << "  Eigen::Matrix<S, 6, 1> hg;                       ///< h_G = Ag v\n";
  o << "};\n\n";
  for (const Fn& f : functions(m)) o << "/// " << f.doc << "\ntemplate <typename S>\n" << sig(f) << ";\n";
  o << "\n";
  for (const char* s : {"double", "float"}) {
    o << "extern template struct Data<" << s << ">;\n";
    for (const Fn& f : functions(m)) {
      std::string g = sig(f);
      const auto p = g.find('(');
      g.insert(p, "<" + std::string(s) + ">");
      std::string params = g;
      // replace S with the scalar in the parameter list
      std::string out;
      for (std::size_t i = 0; i < params.size(); ++i) {
        if (params[i] == 'S' && (i + 1 < params.size()) && (params[i + 1] == '>') && i > 0 && params[i - 1] == '<')
          out += s;
        else
          out += params[i];
      }
      o << "extern template " << out << ";\n";
    }
  }
  o << "\n}  // namespace keel::" << m.name << "\n";
  return o.str();
}

std::string emitDynamicsSource(const Model& m) {
  std::ostringstream o;
  o << generatedBanner(m);
  o << "// Straight-line dynamics of the " << m.name << " model; see codegen/src/emit.hpp for the quantities.\n";
  o << "#include \"" << m.name << "_dynamics.hpp\"\n\n#include <cmath>\n\n#include \"keel/conventions.hpp\"\n"
       "#include \"keel/spatial/small3.hpp\"\n#include \"keel/spatial/sym3.hpp\"\n\n";
  o << "namespace keel::" << m.name << " {\n\n";
  o << "static_assert(keel::kGravity == 9.81, \"regenerate: gravity constants were folded with 9.81\");\n\n";
  o << "namespace {\ntemplate <typename S>\nusing Vec3 = keel::spatial::V3<S>;\ntemplate <typename S>\nusing Mat3 = "
       "keel::spatial::M3<S>;\ntemplate <typename S>\nusing Sym3 = keel::spatial::Sym3<S>;\n}  // namespace\n\n";
  o << "template <typename S>\nData<S>::Data() {\n"
       "  for (auto& x : R_WL) x.setIdentity();\n  for (auto& x : p_WL) x.setZero();\n"
       "  for (auto& x : R_WF) x.setIdentity();\n  for (auto& x : p_WF) x.setZero();\n"
       "  for (auto& x : J) x.setZero();\n  for (auto& x : Jdot_v) x.setZero();\n"
       "  M.setZero();\n  nle.setZero();\n  g.setZero();\n  com.setZero();\n  Jcom.setZero();\n"
       "  Jcom_dot_v.setZero();\n  Ag.setZero();\n  Ag_dot_v.setZero();\n  hg.setZero();\n}\n\n";
  for (const Fn& f : functions(m)) {
    o << "template <typename S>\n" << sig(f) << " {\n  using std::cos;\n  using std::sin;\n" << f.body << "}\n\n";
  }
  for (const char* s : {"double", "float"}) {
    o << "template struct Data<" << s << ">;\n";
    for (const Fn& f : functions(m)) {
      std::string g = sig(f);
      g.insert(g.find('('), "<" + std::string(s) + ">");
      std::string out;
      for (std::size_t i = 0; i < g.size(); ++i) {
        if (g[i] == 'S' && i > 0 && g[i - 1] == '<' && i + 1 < g.size() && g[i + 1] == '>') out += s;
        else out += g[i];
      }
      o << "template " << out << ";\n";
    }
  }
  o << "\n}  // namespace keel::" << m.name << "\n";
  return o.str();
}

std::vector<GeneratedFile> generateAll(const Model& m) {
  return {{m.name + "_model.hpp", emitModelHeader(m)},
          {m.name + "_dynamics.hpp", emitDynamicsHeader(m)},
          {m.name + "_dynamics.cpp", emitDynamicsSource(m)}};
}

}  // namespace keel::codegen
