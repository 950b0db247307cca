// keel-sim: the G1 (and TRON1, tron1_scenarios.hpp) whole-body controller (firmware_lib/include/keel/wbc) closing the loop on the
// Simbody plant (keel_sim_plant), at 1 kHz with zero-order hold.
//
//   keel-sim --robot g1 --scenario NAME [--set key=value ...] [--csv FILE] [--plot FILE.png]
//   keel-sim --robot g1 --scenario showcase [--set out=DIR]
//
// The controller senses the true plant state (options: Gaussian noise noise_q [rad, m],
// noise_v [rad/s, m/s]; delay=1 for one tick of delay). One line of JSON is printed at the end.
// Every tick's commanded solution is checked independently of the QP (sim_checks.hpp): torque
// limits, friction pyramid, unilateral bounds and the CoP polygon. Scenarios: scenarios.hpp.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "keel_sim/scenarios.hpp"
#include "keel_sim/tron1_scenarios.hpp"

namespace {

// Nothing silently ignored: a --set key that no part of the run read fails the run (exit 2),
// after its results are printed.
int checkUnread(const keel::sim::Settings& settings, int rc) {
  const std::vector<std::string> unread = settings.unread();
  for (const std::string& k : unread)
    std::fprintf(stderr, "keel-sim: --set %s was not used by this run (misspelt, or not a key of this scenario; "
                 "host_tests/sim/README.md lists them)\n", k.c_str());
  return unread.empty() ? rc : 2;
}

int run(int argc, char** argv) {
  std::string robot = "g1", scenario = "stand", csv, plot;
  keel::sim::Settings settings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "keel-sim: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--robot") {
      robot = next();
    } else if (a == "--scenario") {
      scenario = next();
    } else if (a == "--set") {
      const std::string kv = next();
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "keel-sim: --set wants key=value, got %s\n", kv.c_str());
        return 2;
      }
      settings.values[kv.substr(0, eq)] = kv.substr(eq + 1);
    } else if (a == "--formulation") {  // weighted|hqp|wbic|wblc|momentum (issue 7)
      settings.values["formulation"] = next();
    } else if (a == "--csv") {
      csv = next();
    } else if (a == "--plot") {
      plot = next();
    } else if (a == "-h" || a == "--help") {
      std::printf(
          "keel-sim --robot g1 --scenario "
          "stand|push|squat|single_leg|swing_circle|hand_reach|mismatch|showcase\n"
          "         [--formulation weighted|hqp|wbic|wblc|momentum]\n"
          "         [--set key=value ...] [--csv FILE] [--plot FILE.png]\n"
          "keel-sim --robot tron1 --scenario step_in_place|walk|turn|push [--set key=value ...] [--csv FILE]\n"
          "keel-sim --robot g1 --scenario step_in_place   (the gait layer stepping the G1 in place)\n");
      return 0;
    } else {
      std::fprintf(stderr, "keel-sim: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
#ifdef KEEL_SIM_HAVE_TRON1
  if (robot == "tron1") {
    keel::sim::Result r;
    if (!keel::sim::runTron1Scenario(scenario, settings, csv, &r)) return 2;
    std::printf("%s\n", keel::sim::toJson(r).c_str());
    return checkUnread(settings, r.pass ? 0 : 1);
  }
#endif
  if (robot != "g1") {
    std::fprintf(stderr, "keel-sim: --robot g1 or tron1\n");
    return 2;
  }
#ifdef KEEL_SIM_HAVE_TRON1
  if (scenario == "step_in_place") {  // the gait layer on the G1 (g1_gait_scenario.cpp)
    keel::sim::Result r;
    if (!keel::sim::runG1GaitScenario(scenario, settings, csv, &r)) return 2;
    std::printf("%s\n", keel::sim::toJson(r).c_str());
    return checkUnread(settings, r.pass ? 0 : 1);
  }
#endif
  if (scenario == "showcase") return checkUnread(settings, keel::sim::runShowcase(settings));
  keel::sim::Result r;
  if (!keel::sim::runScenario(scenario, settings, csv, plot, &r)) return 2;
  std::printf("%s\n", keel::sim::toJson(r).c_str());
  return checkUnread(settings, r.pass ? 0 : 1);
}
}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "keel-sim: %s\n", e.what());
    return 2;
  }
}
