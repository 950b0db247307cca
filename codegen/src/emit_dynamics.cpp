// <robot>_dynamics.hpp/.cpp: the per-tick workspace Data<S> and the public functions, each
// composed from the passes of the emitter families.
#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>

#include "emit.hpp"

namespace keel::codegen {
namespace {

struct Fn {
  std::string name, doc, params;  // params after "Data<S>& d"
  std::string body;
  /// Passes named "<frame_pass>_<frame>" are called only for the frames listed in the
  /// (frames, count) arguments, through a switch (frame-subset functions).
  std::string frame_pass;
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
    if (type != "S" && type != "Vec3<S>" && type != "Mat3<S>" && type != "Sym3<S>" && type != "SinCos<S>") return "";
    std::string rest = t.substr(sp + 1);
    std::size_t e = 0;
    while (e < rest.size() && (std::isalnum(static_cast<unsigned char>(rest[e])) || rest[e] == '_')) ++e;
    return rest.substr(0, e);
  };
  // "X.col(1) = ...", or "X[7] = ..." into an element of an array local (Sw[NV], Sv[NV]).
  auto writes = [](const std::string& l, const std::string& n) {
    const auto b = l.find_first_not_of(' ');
    if (b == std::string::npos) return false;
    if (l.compare(b, n.size() + 1, n + ".") == 0) return true;
    if (l.compare(b, n.size() + 1, n + "[") != 0) return false;
    const auto close = l.find(']', b);
    return close != std::string::npos && l.compare(close, 4, "] = ") == 0;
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
    const std::string body = eliminateDeadLocals(c.str());
    fns.push_back({name, doc, params, body, ""});
  };
  add("forwardKinematics", "Placements of every link (R_WL, p_WL) and operational frame (R_WF, p_WF).",
      kQ, [](Code& c) {
        c.line("//@@pass kinematics");
        emitKinematics(c);
        c.line("//@@pass placements");
        emitLinkAndFrameOutputs(c);
      });
  add("frameJacobians", "Forward kinematics + J[f] (6 x kNv, LOCAL_WORLD_ALIGNED [lin; ang]).", kQ, [](Code& c) {
    c.line("//@@pass kinematics");
    emitKinematics(c);
    c.line("//@@pass placements");
    emitLinkAndFrameOutputs(c);
    c.line("//@@pass motionSubspaces");
    emitMotionSubspaces(c);
    c.line("//@@pass frameJacobians");
    emitFrameJacobians(c);
  });
  add("frameJacobianDrifts", "Forward kinematics + Jdot_v[f] (6, classical acceleration at a = 0, World).",
      std::string(kQ) + kV, [](Code& c) {
        c.line("//@@pass kinematics");
        emitKinematics(c);
        c.line("//@@pass placements");
        emitLinkAndFrameOutputs(c);
        c.line("//@@pass motionSubspaces");
        emitMotionSubspaces(c);
        c.line("//@@pass velocities");
        emitVelocities(c);
        c.line("//@@pass biasAccelerations");
        emitAccelerations(c, AccelMode::Bias);
        c.line("//@@pass frameDrifts");
        emitFrameDrifts(c, false);
      });
  const char* kFrames = ", const OpFrame::Id* frames, int count";
  // The subset functions place only the listed frames (R_WF, p_WF), inside each frame's pass: the
  // link placements R_WL/p_WL (forwardKinematics) are not written (G1, 4 frames: -2.0 k of 8.2 k
  // instructions per call).
  add("frameJacobiansOf",
      "Forward kinematics of the bodies + R_WF[f], p_WF[f], J[f] for the count frames listed in frames only (count <= OpFrame::kCount; other frames, R_WL and p_WL are not written).",
      std::string(kQ) + kFrames, [&](Code& c) {
        c.line("//@@pass kinematics");
        emitKinematics(c);
        c.line("//@@pass motionSubspaces");
        emitMotionSubspaces(c);
        for (const OpFrame& f : m.frames) {
          c.line("//@@pass frameJacobian_" + f.name);
          c.comment("---- placement and frame Jacobian of " + f.name + ", LOCAL_WORLD_ALIGNED: [pdot_WF_W; w_WF_W] = J v");
          emitFrameOutput(c, f);
          emitFrameJacobian(c, f);
        }
      });
  fns.back().frame_pass = "frameJacobian";
  add("frameJacobianDriftsOf",
      "Forward kinematics of the bodies + R_WF[f], p_WF[f], Jdot_v[f] for the count frames listed in frames only (count <= OpFrame::kCount; other frames, R_WL and p_WL are not written).",
      std::string(kQ) + kV + kFrames, [&](Code& c) {
        c.line("//@@pass kinematics");
        emitKinematics(c);
        c.line("//@@pass motionSubspaces");
        emitMotionSubspaces(c);
        c.line("//@@pass velocities");
        emitVelocities(c);
        c.line("//@@pass biasAccelerations");
        emitAccelerations(c, AccelMode::Bias);
        for (const OpFrame& f : m.frames) {
          c.line("//@@pass frameDrift_" + f.name);
          c.comment("---- placement and frame drift of " + f.name + " (classical acceleration of the origin at a = 0, World)");
          emitFrameOutput(c, f);
          emitFrameDrift(c, f, false);
        }
      });
  fns.back().frame_pass = "frameDrift";
  add("crba", "M (kNv x kNv, full symmetric, armature on the joint diagonal) by CRBA.", kQ, [](Code& c) {
    c.line("//@@pass crbaLocal");
    emitLocalCrba(c);
  });
  add("nonLinearEffects", "nle = C(q, v) v + g(q) by RNEA at a = 0.", std::string(kQ) + kV, [](Code& c) {
    c.line("//@@pass nleLocal");
    emitLocalRnea(c, LocalRneaMode::Nle, "d.nle");
  });
  add("gravity", "g(q), the generalised gravity force.", kQ, [](Code& c) {
    c.line("//@@pass gravityLocal");
    emitLocalRnea(c, LocalRneaMode::Gravity, "d.g");
  });
  add("rnea", "tau = M(q) a + C(q, v) v + g(q), armature included (RNEA).",
      std::string(kQ) + kV + ", const TangentVector<S>& a, TangentVector<S>& tau", [](Code& c) {
        c.line("//@@pass rneaLocal");
        emitLocalRnea(c, LocalRneaMode::Full, "tau");
      });
  add("centerOfMass", "com (World) and Jcom (3 x kNv).", kQ, [](Code& c) {
    c.line("//@@pass kinematics");
    emitKinematics(c);
    c.line("//@@pass motionSubspaces");
    emitMotionSubspaces(c);
    c.line("//@@pass bodyFirstMoments");
    emitBodyInertias(c, false);
    c.line("//@@pass compositeFirstMoments");
    emitComposites(c, false);
    c.line("//@@pass crbaLinearForces");
    emitCrbaForces(c, false);
    c.line("//@@pass centerOfMass");
    emitCenterOfMass(c);
    c.line("//@@pass comJacobian");
    emitComJacobian(c);
  });
  add("centerOfMassDrift", "Jcom_dot_v (3): CoM acceleration at a = 0.", std::string(kQ) + kV, [](Code& c) {
    c.line("//@@pass kinematics");
    emitKinematics(c);
    c.line("//@@pass motionSubspaces");
    emitMotionSubspaces(c);
    c.line("//@@pass velocities");
    emitVelocities(c);
    c.line("//@@pass biasAccelerations");
    emitAccelerations(c, AccelMode::Bias);
    c.line("//@@pass bodyFirstMoments");
    emitBodyInertias(c, false);
    c.line("//@@pass bodyLinearForces");
    emitBodyForces(c, false);
    c.line("//@@pass backwardPassLinear");
    emitBackwardPass(c, false);
    c.line("//@@pass comDrift");
    emitComDrift(c, false);
  });
  add("centroidalMomentum", "com, Ag (6 x kNv), hg = Ag v and Ag_dot_v (Orin & Goswami, [lin; ang about CoM], World).",
      std::string(kQ) + kV, [](Code& c) {
        if (c.model.floating) {
          // The centroidal map as in centroidalMap, then the body-coordinate RNEA at a = 0 without
          // joint torques: its root force is the rate of the whole robot's momentum (emit_local.cpp).
          c.line("//@@pass centroidalMapLocal");
          emitLocalCrba(c, true);
          c.line("//@@pass centroidalDriftLocal");
          LocalOutputs o;
          o.sincos = "Lsc";  // the map pass's (recomputing them here measured 2.48 -> 2.89 us)
          o.momentum_rate = true;
          o.momentum = true;
          emitLocalRnea(c, LocalRneaMode::Nle, o);
          return;
        }
        c.line("//@@pass kinematics");
        emitKinematics(c);
        c.line("//@@pass motionSubspaces");
        emitMotionSubspaces(c);
        c.line("//@@pass bodyInertias");
        emitBodyInertias(c, true);
        c.line("//@@pass compositeInertias");
        emitComposites(c, true);
        c.line("//@@pass crbaForces");
        emitCrbaForces(c, true);
        c.line("//@@pass centerOfMass");
        emitCenterOfMass(c);
        c.line("//@@pass centroidalMatrix");
        emitCentroidalMatrix(c);
        c.line("//@@pass velocities");
        emitVelocities(c);
        c.line("//@@pass biasAccelerations");
        emitAccelerations(c, AccelMode::Bias);
        c.line("//@@pass bodyForces");
        emitBodyForces(c, true);
        c.line("//@@pass backwardPass");
        emitBackwardPass(c, true);
        c.line("//@@pass centroidalMomentum");
        emitCentroidalMomentumAndDrift(c, false);
      });
  add("centroidalMap", "com and Ag (6 x kNv) only (Orin & Goswami, [lin; ang about CoM], World): no velocity terms.", kQ,
      [](Code& c) {
        if (c.model.floating) {
          // From the body-coordinate CRBA's base rows (emit_local.cpp): no World-frame body inertias.
          c.line("//@@pass centroidalMapLocal");
          emitLocalCrba(c, true);
          return;
        }
        c.line("//@@pass kinematics");
        emitKinematics(c);
        c.line("//@@pass motionSubspaces");
        emitMotionSubspaces(c);
        c.line("//@@pass bodyInertias");
        emitBodyInertias(c, true);
        c.line("//@@pass compositeInertias");
        emitComposites(c, true);
        c.line("//@@pass crbaForces");
        emitCrbaForces(c, true);
        c.line("//@@pass centerOfMass");
        emitCenterOfMass(c);
        c.line("//@@pass centroidalMatrix");
        emitCentroidalMatrix(c);
      });
  // Not the link placements R_WL, p_WL: no tick reads them, and writing them took 83 of the
  // placement pass's 131 ns and 0.2 us of the G1's update back to back (keel_g1_pass_footprint,
  // 2026-12-16: 3.33 -> 3.11 us). forwardKinematics writes them.
  add("update", "Everything a tick needs except rnea, computed once and shared: R_WF, p_WF, J, Jdot_v, M, nle, g, com, Jcom, Jcom_dot_v, Ag, Ag_dot_v, hg (not the link placements R_WL, p_WL: forwardKinematics).",
      std::string(kQ) + kV, [](Code& c) {
        c.line("//@@pass kinematics");
        emitKinematics(c);
        c.line("//@@pass framePlacements");
        emitLinkAndFrameOutputs(c, false);
        c.line("//@@pass motionSubspaces");
        emitMotionSubspaces(c);
        c.line("//@@pass frameJacobians");
        emitFrameJacobians(c);
        if (c.model.floating) {
          // Two body-coordinate recursions on the kinematics pass's cos/sin and World rotations:
          // the CRBA gives M, its base rows give Ag and Jcom, its composites g; the RNEA at a = 0
          // gives nle, its forward pass the frame drifts and its root force Ag_dot_v.
          LocalOutputs o;
          o.sincos = "sc";
          o.centroidal = true;
          o.com_jacobian = true;
          o.gravity = true;
          c.line("//@@pass updateCrbaLocal");
          emitLocalCrba(c, o);
          o.tau = "d.nle";
          o.momentum_rate = true;
          o.com_drift = true;
          o.momentum = true;
          o.frame_drifts = true;
          c.line("//@@pass updateNleLocal");
          emitLocalRnea(c, LocalRneaMode::Nle, o);
          return;
        }
        c.line("//@@pass bodyInertias");
        emitBodyInertias(c, true);
        c.line("//@@pass compositeInertias");
        emitComposites(c, true);
        c.line("//@@pass crbaForces");
        emitCrbaForces(c, true);
        c.line("//@@pass massMatrix");
        emitMassMatrix(c);
        c.line("//@@pass gravity");
        emitGravity(c);
        c.line("//@@pass centerOfMass");
        emitCenterOfMass(c);
        c.line("//@@pass comJacobian");
        emitComJacobian(c);
        c.line("//@@pass centroidalMatrix");
        emitCentroidalMatrix(c);
        c.line("//@@pass velocities");
        emitVelocities(c);
        c.line("//@@pass biasAccelerationsWithGravity");
        emitAccelerations(c, AccelMode::BiasWithGravity);
        c.line("//@@pass frameDriftsFromGravityOffset");
        emitFrameDrifts(c, true);
        c.line("//@@pass bodyForces");
        emitBodyForces(c, true);
        c.line("//@@pass backwardPass");
        emitBackwardPass(c, true);
        c.line("//@@pass jointForcesNle");
        emitJointForces(c, "d.nle", false);
        c.line("//@@pass comDriftFromGravityOffset");
        emitComDrift(c, true);
        c.line("//@@pass centroidalMomentumFromGravityOffset");
        emitCentroidalMomentumAndDrift(c, true);
      });
  return fns;
}


// ---- splitting public functions into shared pass functions over a workspace ----

bool identChar(char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; }

/// Identifier tokens of a line that are not member accesses (not preceded by '.').
std::vector<std::pair<std::size_t, std::string>> freeIdentifiers(const std::string& l) {
  std::vector<std::pair<std::size_t, std::string>> out;
  std::size_t i = 0;
  while (i < l.size()) {
    if (l.compare(i, 2, "//") == 0) break;
    if (identChar(l[i]) && !std::isdigit(static_cast<unsigned char>(l[i]))) {
      std::size_t j = i;
      while (j < l.size() && identChar(l[j])) ++j;
      const bool member = i > 0 && l[i - 1] == '.';
      if (!member) out.push_back({i, l.substr(i, j - i)});
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(l[i]))) {
      while (i < l.size() && (identChar(l[i]) || l[i] == '.')) ++i;
    } else {
      ++i;
    }
  }
  return out;
}

/// "const T X = ..." / "T X = ..." / "T X;" / "const T X{{...}};" -> (type, name, rest after name).
bool parseDecl(const std::string& l, std::string* type, std::string* name, std::string* rest) {
  std::string t = l.substr(l.find_first_not_of(' '));
  if (t.rfind("const ", 0) == 0) t = t.substr(6);
  const auto sp = t.find(' ');
  if (sp == std::string::npos) return false;
  const std::string ty = t.substr(0, sp);
  if (ty != "S" && ty != "Vec3<S>" && ty != "Mat3<S>" && ty != "Sym3<S>" && ty != "SinCos<S>") return false;
  std::string r = t.substr(sp + 1);
  std::size_t e = 0;
  while (e < r.size() && identChar(r[e])) ++e;
  *type = ty;
  *name = r.substr(0, e);
  *rest = r.substr(e);
  return true;
}

struct Segment {
  std::string pass;
  std::vector<std::string> lines;
};

struct PassFn {
  std::string name, text;  // text: the body after rewriting
  std::vector<std::string> params;  // subset of d, w, q, v, a, tau in this order
};

struct Layout {
  std::vector<std::pair<std::string, std::string>> members;  // (type, name), first-declaration order
  std::vector<PassFn> passes;
  std::vector<std::vector<int>> calls;  // per public function: pass indices
  std::vector<std::vector<std::string>> segments;  // per public function: the segment (pass) names
};

Layout layout(const std::vector<Fn>& fns) {
  Layout L;
  // Split each DCE'd body at the markers.
  std::vector<std::vector<Segment>> segs(fns.size());
  for (std::size_t f = 0; f < fns.size(); ++f) {
    std::istringstream in(fns[f].body);
    for (std::string l; std::getline(in, l);) {
      const auto m = l.find("//@@pass ");
      if (m != std::string::npos) {
        segs[f].push_back({l.substr(m + 9), {}});
        continue;
      }
      if (segs[f].empty()) segs[f].push_back({"prologue", {}});
      segs[f].back().lines.push_back(l);
    }
  }
  // Names declared in one segment and read in another of the same function become workspace
  // members in that function; elsewhere they stay locals (a member is reloaded after every store
  // through d, which may alias it).
  std::vector<std::map<std::string, std::string>> shared(fns.size());
  for (std::size_t f = 0; f < fns.size(); ++f) {
    const auto& fs = segs[f];
    auto& shared_type = shared[f];
    std::map<std::string, std::pair<int, std::string>> decl;  // name -> (segment, type)
    for (std::size_t k = 0; k < fs.size(); ++k)
      for (const std::string& l : fs[k].lines) {
        std::string ty, nm, rest;
        if (parseDecl(l, &ty, &nm, &rest) && !decl.count(nm)) decl[nm] = {int(k), ty};
      }
    for (std::size_t k = 0; k < fs.size(); ++k)
      for (const std::string& l : fs[k].lines)
        for (const auto& id : freeIdentifiers(l)) {
          auto it = decl.find(id.second);
          if (it != decl.end() && it->second.first != int(k)) {
            if (!shared_type.count(id.second)) {
              shared_type[id.second] = it->second.second;
            }
          }
        }
  }
  std::set<std::string> member_seen;
  std::map<std::string, int> pass_index;  // text -> index
  std::map<std::string, int> name_count;
  for (std::size_t f = 0; f < fns.size(); ++f) {
    const auto& shared_type = shared[f];
    std::vector<int> calls;
    std::vector<std::string> seg_names;
    for (const Segment& sg : segs[f]) {
      seg_names.push_back(sg.pass);
      std::string text;
      for (const std::string& l0 : sg.lines) {
        std::string l = l0;
        std::string ty, nm, rest;
        if (parseDecl(l, &ty, &nm, &rest) && shared_type.count(nm)) {
          const bool array = rest.size() > 2 && rest[0] == '[';  // "Vec3<S> Sw[35];"
          if (!member_seen.count(nm)) {
            member_seen.insert(nm);
            L.members.push_back({ty, array ? nm + rest.substr(0, rest.find(']') + 1) : nm});
          }
          const std::string indent = l.substr(0, l.find_first_not_of(' '));
          if (rest == ";" || array) continue;  // "Mat3<S> R_x;": the member exists already
          if (rest.rfind(" = ", 0) == 0) l = indent + nm + rest;
          else if (rest.rfind("{{", 0) == 0) l = indent + nm + " = " + ty + rest;
        }
        // prefix shared names with "w."
        const auto ids = freeIdentifiers(l);
        for (auto it = ids.rbegin(); it != ids.rend(); ++it)
          if (shared_type.count(it->second)) l.insert(it->first, "w.");
        text += l + "\n";
      }
      auto found = pass_index.find(text);
      if (found == pass_index.end()) {
        PassFn pf;
        const int n = ++name_count[sg.pass];
        pf.name = sg.pass + (n > 1 ? std::to_string(n) : "");
        pf.text = text;
        std::set<std::string> used;
        std::istringstream in(text);
        for (std::string l; std::getline(in, l);)
          for (const auto& id : freeIdentifiers(l)) used.insert(id.second);
        for (const char* prm : {"d", "w", "q", "v", "a", "tau"})
          if (used.count(prm)) pf.params.push_back(prm);
        L.passes.push_back(pf);
        found = pass_index.emplace(text, int(L.passes.size()) - 1).first;
      }
      calls.push_back(found->second);
    }
    L.calls.push_back(calls);
    L.segments.push_back(seg_names);
  }
  return L;
}

// A pass reads and writes Data only through d, the workspace only through w (the public functions
// pass d.work as w; no pass names d.work), and only reads q, v: so d, w, q and v are __restrict
// (GCC, Clang). Without it every store into d or w makes the compiler reload the values it had
// loaded from w, q and v. G1, keel_g1_pass_footprint (2026-12-16, 3 interleaved rounds):
// update 3.12-3.14 -> 3.01 us, centroidalMomentum 2.15-2.17 -> 2.08-2.10 us; outputs bitwise the
// same (no floating-point operation changes, only loads). The pass of rnea() (the only one with
// tau, which a caller may alias with v or a) is left without it.
std::string paramDecl(const std::string& p, bool restrict_ok) {
  const std::string r = restrict_ok ? "& __restrict " : "& ";
  if (p == "d") return "Data<S>" + r + "d";
  if (p == "w") return "detail::Work<S>" + r + "w";
  if (p == "q") return "const ConfigVector<S>" + r + "q";
  if (p == "v") return "const TangentVector<S>" + r + "v";
  if (p == "a") return "const TangentVector<S>& a";
  return "TangentVector<S>& tau";
}

std::string instantiate(std::string g, const char* s) {
  g.insert(g.find('('), "<" + std::string(s) + ">");
  std::string out;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g[i] == 'S' && i > 0 && g[i - 1] == '<' && i + 1 < g.size() && g[i + 1] == '>') out += s;
    else out += g[i];
  }
  return out;
}

}  // namespace

std::string emitDynamicsHeader(const Model& m) {
  const std::vector<Fn> fns = functions(m);
  const Layout L = layout(fns);
  std::ostringstream o;
  o << generatedBanner(m);
  o << "// Rigid-body dynamics of the " << m.name << " model: per-tick workspace and free functions.\n"
       "// Conventions: keel/conventions.hpp. API contract: codegen/README.md.\n"
       "#pragma once\n\n#include <Eigen/Core>\n\n#include \"" << m.name << "_model.hpp\"\n"
       "#include \"keel/math/sincos.hpp\"\n#include \"keel/spatial/small3.hpp\"\n#include \"keel/spatial/sym3.hpp\"\n\nnamespace keel::" << m.name << " {\n\n";
  o << "namespace detail {\n/// Intermediate per-body quantities shared between the passes (World axes, base origin;\n"
       "/// see codegen/src/emit.hpp for the naming).\ntemplate <typename S>\nstruct Work {\n";
  for (const auto& mem : L.members) {
    std::string ty = mem.first;
    if (ty == "Vec3<S>") ty = "keel::spatial::V3<S>";
    else if (ty == "Mat3<S>") ty = "keel::spatial::M3<S>";
    else if (ty == "Sym3<S>") ty = "keel::spatial::Sym3<S>";
    else if (ty == "SinCos<S>") ty = "keel::math::SinCos<S>";
    o << "  " << ty << " " << mem.second << ";\n";
  }
  o << "};\n}  // namespace detail\n\n";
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
  o << "  detail::Work<S> work;                            ///< internal: quantities shared between passes\n";
  o << "};\n\n";
  o << "// Arguments: q, v and a must not overlap d (the passes read them as __restrict); tau may be any\n"
       "// vector but d's.\n";
  for (const Fn& f : fns) o << "/// " << f.doc << "\ntemplate <typename S>\n" << sig(f) << ";\n";
  o << "\n";
  for (const char* s : {"double", "float"}) {
    o << "extern template struct Data<" << s << ">;\n";
    for (const Fn& f : fns) o << "extern template " << instantiate(sig(f), s) << ";\n";
  }
  o << "\n}  // namespace keel::" << m.name << "\n";
  return o.str();
}

std::string emitDynamicsSource(const Model& m) {
  const std::vector<Fn> fns = functions(m);
  const Layout L = layout(fns);
  std::ostringstream o;
  o << generatedBanner(m);
  o << "// Straight-line dynamics of the " << m.name << " model; see codegen/src/emit.hpp for the quantities.\n"
       "// Each pass is one straight-line function over every body; the public functions call the\n"
       "// passes they need, in dependency order (update() shares every pass once).\n";
  o << "#include \"" << m.name << "_dynamics.hpp\"\n\n#include <cmath>\n\n#include \"keel/conventions.hpp\"\n\n";
  o << "namespace keel::" << m.name << " {\n\n";
  o << "static_assert(keel::kGravity == 9.81, \"regenerate: gravity constants were folded with 9.81\");\n\n";
  o << "namespace {\ntemplate <typename S>\nusing Vec3 = keel::spatial::V3<S>;\ntemplate <typename S>\nusing Mat3 = "
       "keel::spatial::M3<S>;\ntemplate <typename S>\nusing Sym3 = keel::spatial::Sym3<S>;\ntemplate <typename S>\nusing SinCos = keel::math::SinCos<S>;\n\n";
  for (const PassFn& p : L.passes) {
    std::string params;
    const bool restrict_ok = std::find(p.params.begin(), p.params.end(), "tau") == p.params.end();
    for (const std::string& x : p.params) params += (params.empty() ? "" : ", ") + paramDecl(x, restrict_ok);
    o << "template <typename S>\n[[gnu::noinline]] void " << p.name << "(" << params << ") {\n";
    if (p.text.find("cos(") != std::string::npos) o << "  using std::cos;\n  using std::sin;\n";
    o << p.text << "}\n\n";
  }
  o << "}  // namespace\n\n";
  o << "template <typename S>\nData<S>::Data() : work() {\n"
       "  for (auto& x : R_WL) x.setIdentity();\n  for (auto& x : p_WL) x.setZero();\n"
       "  for (auto& x : R_WF) x.setIdentity();\n  for (auto& x : p_WF) x.setZero();\n"
       "  for (auto& x : J) x.setZero();\n  for (auto& x : Jdot_v) x.setZero();\n"
       "  M.setZero();\n  nle.setZero();\n  g.setZero();\n  com.setZero();\n  Jcom.setZero();\n"
       "  Jcom_dot_v.setZero();\n  Ag.setZero();\n  Ag_dot_v.setZero();\n  hg.setZero();\n}\n\n";
  for (std::size_t f = 0; f < fns.size(); ++f) {
    o << "template <typename S>\n" << sig(fns[f]) << " {\n";
    std::set<std::string> used;
    std::string calls, cases;
    const std::string fp = fns[f].frame_pass.empty() ? std::string("\x01") : fns[f].frame_pass + "_";
    for (std::size_t k = 0; k < L.calls[f].size(); ++k) {
      const PassFn& p = L.passes[L.calls[f][k]];
      const std::string& seg = L.segments[f][k];
      std::string args;
      for (const std::string& x : p.params) {
        args += (args.empty() ? "" : ", ") + (x == "w" ? std::string("d.work") : x);
        used.insert(x == "w" ? "d" : x);
      }
      if (seg.rfind(fp, 0) == 0) {
        // A pass without parameters is empty (e.g. a frame on a fixed base: J = 0, never written).
        cases += "      case OpFrame::" + seg.substr(fp.size()) + ":\n" +
                 (p.params.empty() ? std::string() : "        " + p.name + "(" + args + ");\n") + "        break;\n";
        continue;
      }
      calls += "  " + p.name + "(" + args + ");\n";
    }
    if (!fns[f].frame_pass.empty()) {
      // Bounded by OpFrame::kCount whatever count says; unknown ids are ignored.
      calls += "  for (int i = 0; i < count && i < OpFrame::kCount; ++i) {\n    switch (frames[i]) {\n" + cases +
               "      default:\n        break;\n    }\n  }\n";
    }
    for (const char* prm : {"d", "q", "v", "a", "tau"}) {
      const bool declared = std::string(prm) == "d" || (fns[f].params + ",").find(std::string("& ") + prm + ",") != std::string::npos;
      if (declared && !used.count(prm)) o << "  (void)" << prm << ";\n";
    }
    o << calls << "}\n\n";
  }
  for (const char* s : {"double", "float"}) {
    o << "template struct Data<" << s << ">;\n";
    for (const Fn& f : fns) o << "template " << instantiate(sig(f), s) << ";\n";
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
