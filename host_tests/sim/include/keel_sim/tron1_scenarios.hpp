// Closed-loop TRON1 point-foot scenarios: the gait layer (firmware_lib/include/keel/wbc/gait)
// over the TRON1 WBC (weighted QP, point contacts, friction pyramid, no CoP) on the Simbody plant
// at 1 kHz with zero-order hold. Scenarios: step_in_place, walk, turn, push (README "TRON1").
#pragma once

#include <string>

#include "keel_sim/scenarios.hpp"

namespace keel::sim {

/// Runs a TRON1 scenario; csv: per-tick log file (empty: none). false on an unknown scenario.
bool runTron1Scenario(const std::string& name, const Settings& s, const std::string& csv, Result* r);

/// The same gait layer on the G1 (src/g1_gait_scenario.cpp): `step_in_place` only. false on
/// another name.
bool runG1GaitScenario(const std::string& name, const Settings& s, const std::string& csv, Result* r);

}  // namespace keel::sim
