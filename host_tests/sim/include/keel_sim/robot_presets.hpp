// Plant presets for Keel's two robots. The armature and joint order come from the generated
// models (keel::g1 / keel::tron1 kArmature, kJointNames) when those are built, so the plant
// and the controller share one source of truth.
//
// The G1's plant options and nominal stance (../shared/qp/FORMAT.md §6.1 q_nom): hip pitch
// −0.312, knee 0.669, ankle pitch −0.357, shoulder pitch 0.2, shoulder roll ±0.2 (left +),
// elbow 0.6 rad, all others 0.
#pragma once

#include <string>

#include "keel_sim/plant.hpp"

namespace keel::sim {

/// The 29 G1 joints in Keel/motor order (models/README.md §1.3).
std::vector<std::string> g1JointOrder();
/// G1 armature per joint [kg·m²] (Keel order), the values the controller's model uses.
std::vector<double> g1Armature();
/// Plant options: G1 URDF from KEEL_MODELS_DIR, sole spheres of both ankle_roll links,
/// NOTES.md contact parameters, armature, RK3.
PlantOptions g1PlantOptions();
/// Sum of the G1 URDF masses [kg].
double g1TotalMass();
/// q_nom joint angles (NJ) in the model's joint order.
VecX g1NominalJoints(const simbody::UrdfSimbodyModel& model);

/// TRON1 point-foot: URDF from KEEL_MODELS_DIR, the r = 0.032 m sphere at each foot_*_Link
/// origin, NOTES.md contact parameters, armature (spec: 0.01 kg·m² per joint).
PlantOptions tron1PlantOptions();

}  // namespace keel::sim
