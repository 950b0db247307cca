#include "model_builder.hpp"

#include <Eigen/Eigenvalues>

#include <cctype>
#include <cmath>
#include <map>
#include <set>

namespace keel::codegen {

bool Model::isAncestorOrSelf(int a, int b) const {
  for (int i = b; i >= 0; i = bodies[i].parent)
    if (i == a) return true;
  return false;
}

namespace {

std::string linkTag(const std::string& name) { return "<link name=\"" + name + "\">"; }

/// Combine two sets of mass properties expressed in the same frame (parallel-axis theorem).
MassProperties combine(const MassProperties& a, const MassProperties& b) {
  MassProperties r;
  r.mass = a.mass + b.mass;
  if (r.mass <= 0) return r;
  r.com = (a.mass * a.com + b.mass * b.com) / r.mass;
  auto shift = [&](const MassProperties& x) {
    const Vec3 d = x.com - r.com;
    return Mat3(x.I_c + x.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
  };
  r.I_c = shift(a) + shift(b);
  r.I_c = 0.5 * (r.I_c + r.I_c.transpose()).eval();
  return r;
}

/// Mass properties of a link expressed in a body frame, link placed at X_BL.
MassProperties transformed(const MassProperties& m, const Pose& X_BL) {
  MassProperties r;
  r.mass = m.mass;
  r.com = X_BL.p + X_BL.R * m.com;
  r.I_c = X_BL.R * m.I_c * X_BL.R.transpose();
  r.I_c = 0.5 * (r.I_c + r.I_c.transpose()).eval();
  return r;
}

/// Refuses a link's <inertial> that is not a physical body. A moving body needs m > 0 and a
/// positive definite I_c. A link welded to a fixed base never enters the dynamics, so a zero mass
/// with a zero inertia (the usual URDF placeholder of a world or mounting link) is accepted
/// there; what is given must still be physical (finite, m ≥ 0, I_c positive semidefinite), so a
/// wrong <inertial> is refused rather than silently dropped (a fuzzed fixed-base arm with
/// izz = 1.03 > ixx + iyy = 0.045 on its base link was accepted before). Both: the principal
/// moments within the triangle inequality.
void checkInertial(const std::string& file, const UrdfLink& L, bool moving) {
  const std::string where =
      file + ": " + linkTag(L.name) + (moving ? " <inertial>: " : " <inertial> (welded to the fixed base, unused): ");
  const MassProperties& m = L.inertial;
  if (moving && (!std::isfinite(m.mass) || m.mass <= 0))
    throw Refusal(where + "a moving body needs a positive mass (got " + std::to_string(m.mass) +
                  "); omit <inertial> for a massless link");
  if (!moving && (!std::isfinite(m.mass) || m.mass < 0))
    throw Refusal(where + "the mass must be finite and non-negative (got " + std::to_string(m.mass) + ")");
  if (!m.I_c.allFinite() || !m.com.allFinite()) throw Refusal(where + "non-finite inertia or centre of mass");
  Eigen::SelfAdjointEigenSolver<Mat3> es(m.I_c);
  const Vec3 l = es.eigenvalues();
  const double tol = 1e-9 * l.cwiseAbs().sum();
  if (moving && !(l.minCoeff() > 0)) throw Refusal(where + "the inertia tensor is not positive definite");
  if (!moving && l.minCoeff() < -tol) throw Refusal(where + "the inertia tensor is not positive semidefinite");
  for (int k = 0; k < 3; ++k)
    if (l[(k + 1) % 3] + l[(k + 2) % 3] < l[k] - tol)
      throw Refusal(where + "the principal moments violate the triangle inequality (not a physical body)");
}

int axisIndex(const Vec3& a, double* sign) {
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = Vec3::Unit(k);
    if (a == e) { *sign = 1; return k; }
    if (a == -e) { *sign = -1; return k; }
  }
  *sign = 1;
  return -1;
}

}  // namespace

Model buildModel(const UrdfRobot& urdf, const Spec* spec) {
  Model model;
  model.urdf_file = urdf.file;
  model.urdf_robot_name = urdf.name;
  const std::string& F = urdf.file;

  // Name of the generated namespace.
  if (spec && !spec->robot.empty()) {
    model.name = spec->robot;
  } else {
    std::string n;
    for (char c : urdf.name) n += std::isalnum(static_cast<unsigned char>(c)) ? char(std::tolower(c)) : '_';
    if (n.empty() || std::isdigit(static_cast<unsigned char>(n[0]))) n = "robot_" + n;
    model.name = n;
  }
  if (spec) model.spec_file = spec->file;

  // Base.
  model.floating = spec && spec->has_base ? spec->floating : true;
  if (spec && spec->has_base) {
    if (urdf.linkIndex(spec->base_link) < 0)
      throw Refusal(spec->file + ":" + std::to_string(spec->base_line) + ": base: unknown link '" +
                    spec->base_link + "'");
    if (spec->base_link != urdf.root)
      throw Refusal(spec->file + ":" + std::to_string(spec->base_line) + ": base link '" + spec->base_link +
                    "' is not the URDF root '" + urdf.root + "' (re-rooting is not supported)");
  }

  // Children of each link, in file order of their joints.
  std::map<std::string, std::vector<int>> child_joints;
  for (std::size_t j = 0; j < urdf.joints.size(); ++j) child_joints[urdf.joints[j].parent].push_back(int(j));

  // Depth-first traversal of links; fixed joints weld the child link into the current body.
  model.links.resize(urdf.links.size());
  std::vector<int> urdf_joint_of_body;
  struct Item {
    int link;
    int body;
    Pose X_BL;
  };
  Body root;
  root.link = urdf.root;
  model.bodies.push_back(root);
  urdf_joint_of_body.push_back(-1);
  std::vector<Item> stack{{urdf.linkIndex(urdf.root), 0, Pose{}}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const UrdfLink& L = urdf.links[it.link];
    model.links[it.link] = LinkFrame{L.name, it.body, it.X_BL};
    if (L.has_inertial) {
      const bool moving = model.floating || it.body != 0;
      checkInertial(F, L, moving);
      Body& B = model.bodies[it.body];
      B.mp = combine(B.mp, transformed(L.inertial, it.X_BL));
    }
    const auto& kids = child_joints[L.name];
    // Push in reverse so the first joint in file order is visited first.
    std::vector<Item> next;
    for (int j : kids) {
      const UrdfJoint& J = urdf.joints[j];
      const int child = urdf.linkIndex(J.child);
      const Pose X = compose(it.X_BL, J.origin);
      if (J.type == JointType::Fixed) {
        next.push_back({child, it.body, X});
      } else {
        Body b;
        b.link = J.child;
        b.parent = it.body;
        b.X_PJ = X;
        model.bodies.push_back(b);
        urdf_joint_of_body.push_back(j);
        const int bi = int(model.bodies.size()) - 1;
        model.bodies[it.body].children.push_back(bi);
        next.push_back({child, bi, Pose{}});
      }
    }
    for (auto r = next.rbegin(); r != next.rend(); ++r) stack.push_back(*r);
  }
  // The stack traversal creates bodies in the order their joints are met, which is not
  // preorder when a welded link has moving children. Renumber bodies in true preorder.
  {
    std::vector<int> order;
    std::vector<int> st{0};
    while (!st.empty()) {
      const int b = st.back();
      st.pop_back();
      order.push_back(b);
      const auto& ch = model.bodies[b].children;
      for (auto r = ch.rbegin(); r != ch.rend(); ++r) st.push_back(*r);
    }
    std::vector<int> newIndex(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) newIndex[order[k]] = int(k);
    std::vector<Body> nb(order.size());
    std::vector<int> nj(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      nb[k] = model.bodies[order[k]];
      nj[k] = urdf_joint_of_body[order[k]];
      if (nb[k].parent >= 0) nb[k].parent = newIndex[nb[k].parent];
      for (int& c : nb[k].children) c = newIndex[c];
    }
    model.bodies = nb;
    urdf_joint_of_body = nj;
    for (LinkFrame& l : model.links) l.body = newIndex[l.body];
  }

  // Joints: URDF file order of the moving joints, or the spec's order.
  std::vector<int> moving;  // urdf joint indices in v order
  for (std::size_t j = 0; j < urdf.joints.size(); ++j)
    if (urdf.joints[j].type != JointType::Fixed) moving.push_back(int(j));
  std::vector<double> armature(urdf.joints.size(), 0.0);
  if (spec && !spec->joints.empty()) {
    std::vector<int> order;
    for (const SpecJoint& sj : spec->joints) {
      const int j = urdf.jointIndex(sj.name);
      const std::string where = spec->file + ":" + std::to_string(sj.line);
      if (j < 0) throw Refusal(where + ": joint: unknown joint '" + sj.name + "'");
      if (urdf.joints[j].type == JointType::Fixed)
        throw Refusal(where + ": joint '" + sj.name + "' is a fixed joint (only moving joints are listed)");
      order.push_back(j);
      armature[j] = sj.armature;
    }
    for (int j : moving) {
      bool listed = false;
      for (int o : order) listed |= o == j;
      if (!listed)
        throw Refusal(spec->file + ": the joint list misses the moving joint '" + urdf.joints[j].name +
                      "' (list every moving joint, or none)");
    }
    moving = order;
  }
  const int base_dofs = model.floating ? 6 : 0;
  for (std::size_t k = 0; k < moving.size(); ++k) {
    const UrdfJoint& U = urdf.joints[moving[k]];
    Joint J;
    J.name = U.name;
    J.type = U.type;
    J.axis = U.axis;
    J.axis_index = axisIndex(U.axis, &J.axis_sign);
    J.v = base_dofs + int(k);
    J.q = (model.floating ? 7 : 0) + int(k);
    J.has_limits = U.has_limits;
    J.lower = U.lower;
    J.upper = U.upper;
    J.velocity = U.velocity;
    J.effort = U.effort;
    J.armature = armature[moving[k]];
    for (std::size_t b = 0; b < model.bodies.size(); ++b)
      if (urdf_joint_of_body[b] == moving[k]) {
        J.body = int(b);
        model.bodies[b].joint = int(k);
      }
    model.joints.push_back(J);
  }
  model.nj = int(model.joints.size());
  model.nv = base_dofs + model.nj;
  model.nq = (model.floating ? 7 : 0) + model.nj;

  // Subtree masses (children have larger indices in preorder).
  for (auto& b : model.bodies) b.subtree_mass = b.mp.mass;
  for (int b = int(model.bodies.size()) - 1; b > 0; --b)
    model.bodies[model.bodies[b].parent].subtree_mass += model.bodies[b].subtree_mass;
  for (const Body& b : model.bodies) model.total_mass += b.mp.mass;
  for (std::size_t b = 1; b < model.bodies.size(); ++b)
    if (!(model.bodies[b].subtree_mass > 0))
      throw Refusal(F + ": <joint name=\"" + model.joints[model.bodies[b].joint].name +
                    "\">: the joint moves no mass (its subtree is massless): M would be singular");
  if (model.floating && !(model.total_mass > 0)) throw Refusal(F + ": the floating robot has no mass");

  // Operational frames.
  if (spec && !spec->frames.empty()) {
    for (const SpecFrame& sf : spec->frames) {
      const int l = urdf.linkIndex(sf.link);
      if (l < 0)
        throw Refusal(spec->file + ":" + std::to_string(sf.line) + ": frame '" + sf.name + "': unknown link '" +
                      sf.link + "'");
      OpFrame f;
      f.name = sf.name;
      f.link = sf.link;
      f.body = model.links[l].body;
      f.xyz = sf.xyz;
      f.rpy = sf.rpy;
      Pose X_LF;
      X_LF.R = rotationFromRpy(sf.rpy[0], sf.rpy[1], sf.rpy[2]);
      X_LF.p = sf.xyz;
      f.X_BF = compose(model.links[l].X_BL, X_LF);
      model.frames.push_back(f);
    }
  } else {
    for (const LinkFrame& l : model.links) {
      OpFrame f;
      f.name = l.name;
      f.link = l.name;
      f.body = l.body;
      f.X_BF = l.X_BL;
      model.frames.push_back(f);
    }
  }

  // Every name used as a C++ identifier must be one, and unique.
  auto ident = [&](const std::string& n, const std::string& what) {
    bool ok = !n.empty() && (std::isalpha(static_cast<unsigned char>(n[0])) || n[0] == '_');
    for (char c : n) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!ok) throw Refusal(F + ": " + what + " name '" + n + "' is not a C++ identifier (needed for the generated enum)");
    if (n == "kCount") throw Refusal(F + ": " + what + " name 'kCount' is reserved");
  };
  for (const LinkFrame& l : model.links) ident(l.name, "link");
  for (const Joint& j : model.joints) ident(j.name, "joint");
  return model;
}

}  // namespace keel::codegen
