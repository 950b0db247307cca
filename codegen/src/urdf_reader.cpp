#include "urdf_reader.hpp"

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <console_bridge/console.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace keel::codegen {

Mat3 rotationFromRpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Mat3 Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  Rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return Rz * Ry * Rx;
}

int UrdfRobot::linkIndex(const std::string& n) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return int(i);
  return -1;
}
int UrdfRobot::jointIndex(const std::string& n) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return int(i);
  return -1;
}

namespace {

/// Captures urdfdom's console_bridge messages so they can be quoted in a refusal.
class Capture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

std::string jointTag(const std::string& name) { return "<joint name=\"" + name + "\">"; }
std::string linkTag(const std::string& name) { return "<link name=\"" + name + "\">"; }

/// Parses "x y z" with strtod (accepts nan/inf so they can be named in the refusal).
bool parseTriple(const char* text, double out[3]) {
  if (!text) return false;
  const char* s = text;
  for (int k = 0; k < 3; ++k) {
    char* end = nullptr;
    out[k] = std::strtod(s, &end);
    if (end == s) return false;
    s = end;
  }
  return true;
}

Mat3 quatToMatrix(const urdf::Rotation& r) {
  double x, y, z, w;
  r.getQuaternion(x, y, z, w);
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  x /= n; y /= n; z /= n; w /= n;
  Mat3 R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
       2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
       2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return R;
}

Pose toPose(const urdf::Pose& p) {
  Pose X;
  X.R = quatToMatrix(p.rotation);
  X.p = Vec3(p.position.x, p.position.y, p.position.z);
  return X;
}

}  // namespace

UrdfRobot readUrdf(const std::string& path) {
  UrdfRobot robot;
  robot.file = path;
  const std::string& F = path;

  std::ifstream in(path, std::ios::binary);
  if (!in) throw Refusal(F + ": cannot open the file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string xml = buf.str();

  // 1. Well-formed XML (TinyXML reports the row and column).
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    std::ostringstream os;
    os << F << ": malformed XML at line " << doc.ErrorRow() << ", column " << doc.ErrorCol() << ": "
       << doc.ErrorDesc();
    throw Refusal(os.str());
  }
  const TiXmlElement* xrobot = doc.RootElement();
  if (!xrobot || std::string(xrobot->Value()) != "robot")
    throw Refusal(F + ": the root element is not <robot>");
  robot.name = xrobot->Attribute("name") ? xrobot->Attribute("name") : "";

  // 2. File order, joint types, mimic, axes, topology — from the XML itself.
  struct XJoint {
    std::string name, type, parent, child;
  };
  std::vector<std::string> link_order;
  std::vector<XJoint> xjoints;
  std::set<std::string> link_set;
  for (const TiXmlElement* e = xrobot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Value();
    const char* name = e->Attribute("name");
    if (tag == "link") {
      if (!name) throw Refusal(F + ": a <link> has no name");
      if (!link_set.insert(name).second) throw Refusal(F + ": " + linkTag(name) + ": duplicate link name");
      link_order.push_back(name);
    } else if (tag == "joint") {
      if (!name) throw Refusal(F + ": a <joint> has no name");
      XJoint j;
      j.name = name;
      j.type = e->Attribute("type") ? e->Attribute("type") : "";
      const TiXmlElement* p = e->FirstChildElement("parent");
      const TiXmlElement* c = e->FirstChildElement("child");
      if (!p || !p->Attribute("link")) throw Refusal(F + ": " + jointTag(name) + ": no <parent link=...>");
      if (!c || !c->Attribute("link")) throw Refusal(F + ": " + jointTag(name) + ": no <child link=...>");
      j.parent = p->Attribute("link");
      j.child = c->Attribute("link");
      for (const XJoint& o : xjoints)
        if (o.name == j.name) throw Refusal(F + ": " + jointTag(name) + ": duplicate joint name");
      if (j.type == "floating" || j.type == "planar")
        throw Refusal(F + ": " + jointTag(name) + ": joint type '" + j.type +
                      "' is not supported inside the tree (the floating base is set by the spec)");
      if (j.type != "fixed" && j.type != "revolute" && j.type != "continuous" && j.type != "prismatic")
        throw Refusal(F + ": " + jointTag(name) + ": unknown joint type '" + j.type + "'");
      if (e->FirstChildElement("mimic"))
        throw Refusal(F + ": " + jointTag(name) + ": mimic joints are not supported");
      if (j.type != "fixed") {
        const TiXmlElement* ax = e->FirstChildElement("axis");
        if (ax) {
          double a[3];
          if (!parseTriple(ax->Attribute("xyz"), a))
            throw Refusal(F + ": " + jointTag(name) + ": <axis xyz> is not three numbers");
          if (!std::isfinite(a[0]) || !std::isfinite(a[1]) || !std::isfinite(a[2]))
            throw Refusal(F + ": " + jointTag(name) + ": the axis of a moving joint is not finite");
          if (std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) < 1e-9)
            throw Refusal(F + ": " + jointTag(name) + ": the axis of a moving joint is zero");
        }
      }
      xjoints.push_back(j);
    }
  }
  if (link_order.empty()) throw Refusal(F + ": <robot> has no <link>");

  std::map<std::string, std::string> parent_joint;  // child link -> joint
  for (const XJoint& j : xjoints) {
    if (!link_set.count(j.parent))
      throw Refusal(F + ": " + jointTag(j.name) + ": parent link '" + j.parent + "' does not exist");
    if (!link_set.count(j.child))
      throw Refusal(F + ": " + jointTag(j.name) + ": child link '" + j.child + "' does not exist");
    auto it = parent_joint.find(j.child);
    if (it != parent_joint.end())
      throw Refusal(F + ": " + jointTag(j.name) + ": link '" + j.child + "' is already the child of joint '" +
                    it->second + "': the kinematic graph has a loop (not a tree)");
    parent_joint[j.child] = j.name;
  }
  std::vector<std::string> roots;
  for (const std::string& l : link_order)
    if (!parent_joint.count(l)) roots.push_back(l);
  if (roots.empty())
    throw Refusal(F + ": no root link: every link is the child of a joint (the joints form a loop)");
  if (roots.size() > 1) {
    std::string list;
    for (const std::string& r : roots) list += (list.empty() ? "" : ", ") + r;
    throw Refusal(F + ": several root links (" + list + "): the links do not form one tree");
  }
  robot.root = roots[0];
  {  // every link reachable from the root, else the rest is a loop
    std::set<std::string> seen{robot.root};
    bool grew = true;
    while (grew) {
      grew = false;
      for (const XJoint& j : xjoints)
        if (seen.count(j.parent) && !seen.count(j.child)) {
          seen.insert(j.child);
          grew = true;
        }
    }
    for (const XJoint& j : xjoints)
      if (!seen.count(j.child))
        throw Refusal(F + ": " + jointTag(j.name) + ": link '" + j.child +
                      "' is not reachable from the root '" + robot.root + "': the kinematic graph has a loop");
  }

  // 3. Numbers from urdfdom.
  Capture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw Refusal(F + ": urdfdom rejected the file: " + (capture.errors.empty() ? "(no message)" : capture.errors));

  for (const std::string& ln : link_order) {
    UrdfLink L;
    L.name = ln;
    urdf::LinkConstSharedPtr ul = model->getLink(ln);
    if (!ul) throw Refusal(F + ": " + linkTag(ln) + ": missing from urdfdom's model");
    if (ul->inertial) {
      L.has_inertial = true;
      const urdf::Inertial& in = *ul->inertial;
      L.inertial.mass = in.mass;
      Mat3 I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Pose X = toPose(in.origin);
      L.inertial.com = X.p;
      L.inertial.I_c = X.R * I * X.R.transpose();
      L.inertial.I_c = 0.5 * (L.inertial.I_c + L.inertial.I_c.transpose()).eval();
    }
    robot.links.push_back(L);
  }
  for (const XJoint& xj : xjoints) {
    urdf::JointConstSharedPtr uj = model->getJoint(xj.name);
    if (!uj) throw Refusal(F + ": " + jointTag(xj.name) + ": missing from urdfdom's model");
    UrdfJoint J;
    J.name = xj.name;
    J.parent = xj.parent;
    J.child = xj.child;
    J.origin = toPose(uj->parent_to_joint_origin_transform);
    switch (uj->type) {
      case urdf::Joint::FIXED: J.type = JointType::Fixed; break;
      case urdf::Joint::REVOLUTE: J.type = JointType::Revolute; break;
      case urdf::Joint::CONTINUOUS: J.type = JointType::Continuous; break;
      case urdf::Joint::PRISMATIC: J.type = JointType::Prismatic; break;
      default: throw Refusal(F + ": " + jointTag(xj.name) + ": unsupported joint type");
    }
    if (J.type != JointType::Fixed) {
      Vec3 a(uj->axis.x, uj->axis.y, uj->axis.z);
      if (!a.allFinite()) throw Refusal(F + ": " + jointTag(xj.name) + ": the axis of a moving joint is not finite");
      if (a.norm() < 1e-9) throw Refusal(F + ": " + jointTag(xj.name) + ": the axis of a moving joint is zero");
      J.axis = a / a.norm();
      if (uj->limits) {
        J.has_limits = true;
        J.lower = uj->limits->lower;
        J.upper = uj->limits->upper;
        J.velocity = uj->limits->velocity;
        J.effort = uj->limits->effort;
      }
    }
    robot.joints.push_back(J);
  }
  return robot;
}

}  // namespace keel::codegen
