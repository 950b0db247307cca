#include "spec.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace keel::codegen {
namespace {

bool isIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

double number(const std::string& tok, const std::string& where) {
  char* end = nullptr;
  const double x = std::strtod(tok.c_str(), &end);
  if (tok.empty() || *end != '\0' || !std::isfinite(x))
    throw Refusal(where + ": '" + tok + "' is not a finite number");
  return x;
}

}  // namespace

Spec readSpec(const std::string& path) {
  Spec spec;
  spec.file = path;
  std::ifstream in(path);
  if (!in) throw Refusal(path + ": cannot open the spec file");
  std::string raw;
  int line_no = 0;
  std::set<std::string> joint_names, frame_names;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no);
    const auto hash = raw.find('#');
    if (hash != std::string::npos) raw.resize(hash);
    std::istringstream ls(raw);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    const std::string& key = tok[0];
    if (key == "robot") {
      if (tok.size() != 2 || !isIdentifier(tok[1]))
        throw Refusal(where + ": expected 'robot <identifier>'");
      spec.robot = tok[1];
    } else if (key == "base") {
      if (tok.size() != 3 || (tok[1] != "floating" && tok[1] != "fixed"))
        throw Refusal(where + ": expected 'base floating|fixed <link>'");
      spec.has_base = true;
      spec.floating = tok[1] == "floating";
      spec.base_link = tok[2];
      spec.base_line = line_no;
    } else if (key == "joint") {
      if (tok.size() != 3) throw Refusal(where + ": expected 'joint <urdf joint name> <armature kg m^2>'");
      SpecJoint j;
      j.name = tok[1];
      j.armature = number(tok[2], where);
      if (j.armature < 0) throw Refusal(where + ": joint '" + j.name + "': negative armature");
      j.line = line_no;
      if (!joint_names.insert(j.name).second) throw Refusal(where + ": joint '" + j.name + "' listed twice");
      spec.joints.push_back(j);
    } else if (key == "frame") {
      if (tok.size() != 6 && tok.size() != 9)
        throw Refusal(where + ": expected 'frame <name> <link> <x> <y> <z> [<roll> <pitch> <yaw>]'");
      SpecFrame f;
      f.name = tok[1];
      f.link = tok[2];
      if (!isIdentifier(f.name)) throw Refusal(where + ": frame name '" + f.name + "' is not a C++ identifier");
      for (int k = 0; k < 3; ++k) f.xyz[k] = number(tok[3 + k], where);
      if (tok.size() == 9)
        for (int k = 0; k < 3; ++k) f.rpy[k] = number(tok[6 + k], where);
      f.line = line_no;
      if (!frame_names.insert(f.name).second) throw Refusal(where + ": frame '" + f.name + "' defined twice");
      spec.frames.push_back(f);
    } else {
      throw Refusal(where + ": unknown keyword '" + key + "' (expected robot, base, joint or frame)");
    }
  }
  return spec;
}

}  // namespace keel::codegen
