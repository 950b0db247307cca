// G1 plant options and nominal stance; see g1_stance.hpp.
#include "keel_sim/robot_presets.hpp"

#include <stdexcept>

#if __has_include("g1_model.hpp")
#include "g1_model.hpp"
#define KEEL_SIM_HAVE_G1_MODEL 1
#endif
#if __has_include("tron1_model.hpp")
#include "tron1_model.hpp"
#define KEEL_SIM_HAVE_TRON1_MODEL 1
#endif

namespace keel::sim {

std::vector<std::string> g1JointOrder() {
#ifdef KEEL_SIM_HAVE_G1_MODEL
  return std::vector<std::string>(keel::g1::kJointNames, keel::g1::kJointNames + keel::g1::kNj);
#else
  return {};  // urdfdom depth-first order equals the file/motor order for the G1 (models/README.md)
#endif
}

std::vector<double> g1Armature() {
#ifdef KEEL_SIM_HAVE_G1_MODEL
  // The controller's values (the spec's armature column, compiled into the generated model).
  return std::vector<double>(keel::g1::kArmature, keel::g1::kArmature + keel::g1::kNj);
#else
  // Without the generated model: NOTES.md's order of magnitude, 0.01 kg·m² on every joint.
  return std::vector<double>(29, 0.01);
#endif
}

PlantOptions g1PlantOptions() {
  PlantOptions o;
  o.urdf = std::string(KEEL_MODELS_DIR) + "/g1_29dof.urdf";
  o.joint_order = g1JointOrder();
  o.armature = g1Armature();
  o.contact_links = {"left_ankle_roll_link", "right_ankle_roll_link"};
  return o;  // ContactParams defaults are NOTES.md's values
}

double g1TotalMass() { return 33.341142; }

VecX g1NominalJoints(const simbody::UrdfSimbodyModel& model) {
  VecX q = VecX::Zero(model.nj());
  for (int j = 0; j < model.nj(); ++j) {
    const std::string& n = model.joints()[j].name;
    auto is = [&](const char* s) { return n == s; };
    if (is("left_hip_pitch_joint") || is("right_hip_pitch_joint")) q[j] = -0.312;
    if (is("left_knee_joint") || is("right_knee_joint")) q[j] = 0.669;
    if (is("left_ankle_pitch_joint") || is("right_ankle_pitch_joint")) q[j] = -0.357;
    if (is("left_shoulder_pitch_joint") || is("right_shoulder_pitch_joint")) q[j] = 0.2;
    if (is("left_shoulder_roll_joint")) q[j] = 0.2;
    if (is("right_shoulder_roll_joint")) q[j] = -0.2;
    if (is("left_elbow_joint") || is("right_elbow_joint")) q[j] = 0.6;
  }
  return q;
}

PlantOptions tron1PlantOptions() {
  PlantOptions o;
  o.urdf = std::string(KEEL_MODELS_DIR) + "/pointfoot_PF_TRON1A.urdf";
#ifdef KEEL_SIM_HAVE_TRON1_MODEL
  o.joint_order.assign(keel::tron1::kJointNames, keel::tron1::kJointNames + keel::tron1::kNj);
  o.armature.assign(keel::tron1::kArmature, keel::tron1::kArmature + keel::tron1::kNj);
#else
  o.armature.assign(6, 0.01);  // the spec's value (MJCF default)
#endif
  o.contact_links = {"foot_L_Link", "foot_R_Link"};
  return o;
}

}  // namespace keel::sim
