// URDF -> Simbody builder; the modelling choices are documented in urdf_simbody_model.hpp.
#include "keel_simbody/urdf_simbody_model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

namespace keel::simbody {

using SimTK::Inertia;
using SimTK::MassProperties;
using SimTK::Mat33;
using SimTK::MobilizedBody;
using SimTK::MobilizedBodyIndex;
using SimTK::Quaternion;
using SimTK::Rotation;
using SimTK::Transform;
using SimTK::UnitVec3;
using SimTK::Vec3;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

Transform toTransform(const urdf::Pose& pose) {
  // urdfdom's Rotation is a unit quaternion stored x, y, z, w; Simbody's Quaternion is (w, x, y, z).
  const Rotation R(Quaternion(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z));
  return Transform(R, Vec3(pose.position.x, pose.position.y, pose.position.z));
}

/// Mass properties of a URDF link about its own origin, in its own frame (see header).
MassProperties linkMassProperties(const urdf::Link& link, double scale, double* mass, Vec3* com) {
  if (!link.inertial) {
    *mass = 0.0;
    *com = Vec3(0);
    return MassProperties(0.0, Vec3(0), Inertia(0.0));
  }
  const urdf::Inertial& in = *link.inertial;
  const double m = in.mass * scale;
  const Transform X_LI = toTransform(in.origin);
  Mat33 I_I;  // about the CoM, in the <inertial> frame
  I_I = Mat33(in.ixx, in.ixy, in.ixz,  //
              in.ixy, in.iyy, in.iyz,  //
              in.ixz, in.iyz, in.izz);
  I_I *= scale;
  const Mat33 R = X_LI.R().asMat33();
  const Mat33 I_c_L = R * I_I * ~R;  // about the CoM, in link axes
  const Vec3 c = X_LI.p();
  Mat33 shift;  // m (|c|² 1 − c cᵀ)
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) shift(r, k) = m * ((r == k ? (~c * c) : 0.0) - c[r] * c[k]);
  Mat33 I_o = I_c_L + shift;
  // Symmetrise exactly (rotation round-off) before handing to Simbody's Inertia.
  const Inertia I_Lo(I_o(0, 0), I_o(1, 1), I_o(2, 2), 0.5 * (I_o(0, 1) + I_o(1, 0)),
                     0.5 * (I_o(0, 2) + I_o(2, 0)), 0.5 * (I_o(1, 2) + I_o(2, 1)));
  *mass = m;
  *com = c;
  return MassProperties(m, c, I_Lo);
}

}  // namespace

UrdfSimbodyModel::UrdfSimbodyModel(const std::string& urdf_path, const ModelOptions& options)
    : matter_(system_), forces_(system_), floating_(options.floating_base) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf_path);
  if (!model) fail(urdf_path, "urdfdom could not parse the file");
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) fail(urdf_path, "no root link");

  for (const auto& kv : options.mass_scale)
    if (!model->getLink(kv.first)) fail(urdf_path, "mass_scale names unknown link '" + kv.first + "'");
  auto scaleOf = [&](const std::string& name) {
    const auto it = options.mass_scale.find(name);
    return it == options.mass_scale.end() ? 1.0 : it->second;
  };
  auto addLink = [&](const urdf::Link& link, MobilizedBodyIndex mobod, double m, const Vec3& c) {
    link_index_[link.name] = static_cast<int>(links_.size());
    links_.push_back(LinkBody{link.name, mobod, m, c});
    total_mass_ += m;
  };

  // Root body.
  {
    double m;
    Vec3 c;
    const MassProperties mp = linkMassProperties(*root, scaleOf(root->name), &m, &c);
    const SimTK::Body::Rigid body(mp);
    if (floating_) {
      MobilizedBody::Free free(matter_.Ground(), Transform(), body, Transform());
      base_ = free.getMobilizedBodyIndex();
    } else {
      MobilizedBody::Weld weld(matter_.Ground(), Transform(), body, Transform());
      base_ = weld.getMobilizedBodyIndex();
    }
    addLink(*root, base_, m, c);
  }

  // Depth-first over the tree (explicit stack); parents are always built before children.
  std::map<std::string, JointDof> moving;  // by joint name
  std::vector<std::string> dfs_order;
  std::vector<std::pair<urdf::LinkConstSharedPtr, MobilizedBodyIndex>> stack;
  stack.emplace_back(root, base_);
  while (!stack.empty()) {
    const auto [parent_link, parent_mobod] = stack.back();
    stack.pop_back();
    // Push in reverse so that the first child is processed first (only affects dfs_order).
    for (auto it = parent_link->child_joints.rbegin(); it != parent_link->child_joints.rend(); ++it) {
      const urdf::Joint& joint = **it;
      const urdf::LinkConstSharedPtr child = model->getLink(joint.child_link_name);
      if (!child) fail(urdf_path, "joint '" + joint.name + "' has no child link");
      double m;
      Vec3 c;
      const SimTK::Body::Rigid body(linkMassProperties(*child, scaleOf(child->name), &m, &c));
      const Transform X_PJ = toTransform(joint.parent_to_joint_origin_transform);
      MobilizedBody& parent = matter_.updMobilizedBody(parent_mobod);
      MobilizedBodyIndex mobod;
      if (joint.type == urdf::Joint::FIXED) {
        MobilizedBody::Weld weld(parent, X_PJ, body, Transform());
        mobod = weld.getMobilizedBodyIndex();
      } else if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS ||
                 joint.type == urdf::Joint::PRISMATIC) {
        const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
        const double n = axis.norm();
        if (!(n > 0.0) || !std::isfinite(n)) fail(urdf_path, "joint '" + joint.name + "': zero axis");
        const bool prismatic = joint.type == urdf::Joint::PRISMATIC;
        // R_align: the mobilizer's own axis (z for Pin, x for Slider) onto the URDF axis.
        const Rotation R_align(UnitVec3(axis / n), prismatic ? SimTK::CoordinateAxis(SimTK::XAxis) : SimTK::CoordinateAxis(SimTK::ZAxis));
        const Transform X_PF(X_PJ.R() * R_align, X_PJ.p());
        const Transform X_CM(R_align, Vec3(0));
        if (prismatic) {
          MobilizedBody::Slider slider(parent, X_PF, body, X_CM);
          mobod = slider.getMobilizedBodyIndex();
        } else {
          MobilizedBody::Pin pin(parent, X_PF, body, X_CM);
          mobod = pin.getMobilizedBodyIndex();
        }
        JointDof dof;
        dof.name = joint.name;
        dof.mobod = mobod;
        const double inf = std::numeric_limits<double>::infinity();
        dof.lower = -inf;
        dof.upper = inf;
        if (joint.limits) {
          if (joint.type != urdf::Joint::CONTINUOUS) {
            dof.lower = joint.limits->lower;
            dof.upper = joint.limits->upper;
          }
          dof.velocity = joint.limits->velocity;
          dof.effort = joint.limits->effort;
        }
        moving[joint.name] = dof;
        dfs_order.push_back(joint.name);
      } else {
        fail(urdf_path, "joint '" + joint.name + "': floating/planar joints inside the tree are not supported");
      }
      addLink(*child, mobod, m, c);
      stack.emplace_back(child, mobod);
    }
  }

  const std::vector<std::string>& order = options.joint_order.empty() ? dfs_order : options.joint_order;
  if (order.size() != moving.size())
    fail(urdf_path, "joint_order has " + std::to_string(order.size()) + " names, the URDF has " +
                        std::to_string(moving.size()) + " moving joints");
  std::set<std::string> seen;
  for (const std::string& name : order) {
    const auto it = moving.find(name);
    if (it == moving.end()) fail(urdf_path, "joint_order names unknown moving joint '" + name + "'");
    if (!seen.insert(name).second) fail(urdf_path, "joint_order names '" + name + "' twice");
    joints_.push_back(it->second);
  }

  if (options.add_gravity_force)
    SimTK::Force::Gravity(forces_, matter_, -SimTK::ZAxis, 9.81);
}

void UrdfSimbodyModel::finalize() {
  if (finalized_) return;
  system_.realizeTopology();
  default_state_ = system_.getDefaultState();
  system_.realizeModel(default_state_);
  const SimTK::State& s = default_state_;
  const MobilizedBody& b = base();
  if (floating_) {
    base_u_index_ = static_cast<int>(b.getFirstUIndex(s));
    base_q_index_ = static_cast<int>(b.getFirstQIndex(s));
    if (b.getNumU(s) != 6 || b.getNumQ(s) != 7)
      throw std::runtime_error("Free mobilizer is not in quaternion mode (nq != 7)");
  }
  joint_u_index_.clear();
  joint_q_index_.clear();
  for (const JointDof& j : joints_) {
    const MobilizedBody& mb = matter_.getMobilizedBody(j.mobod);
    joint_u_index_.push_back(static_cast<int>(mb.getFirstUIndex(s)));
    joint_q_index_.push_back(static_cast<int>(mb.getFirstQIndex(s)));
  }
  system_.realize(default_state_, SimTK::Stage::Position);
  finalized_ = true;
}

const LinkBody& UrdfSimbodyModel::link(const std::string& name) const {
  const auto it = link_index_.find(name);
  if (it == link_index_.end()) throw std::runtime_error("unknown link '" + name + "'");
  return links_[static_cast<size_t>(it->second)];
}

}  // namespace keel::simbody
