// Image `g1_wbc` (S = double) / `g1_wbc_f32` (KEEL_WBC_SCALAR=float): 300 full G1 controller ticks
// on states recorded in the Simbody closed loop (recorded/g1_ticks.hpp: CoM shift onto the left
// foot, right-foot lift-off ramp at tick 1200, single support), wbc_ticks.hpp.
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <type_traits>
#include <keel/wbc/robots/g1.hpp>

#include "g1_ticks.hpp"
#include "replay.hpp"
#include "wbc_ticks.hpp"

namespace keel::firmware {
namespace {

namespace ws = wbc_schedule;
namespace rec = recorded::g1;
using Ctrl = keel::wbc::Controller<keel::wbc::G1Robot, keel::qp::Solver, keel::wbc::DirectForce, KEEL_WBC_SCALAR>;
using Rec = Recording<rec::kFirstTick, rec::kTicks, rec::kTauStride, rec::kFallbackTicks, rec::kQ, rec::kV, rec::kTau>;

Ctrl controller;  // static (.bss): Data, Problem, Solver workspaces

}  // namespace

int runWorkload(Replay& r) {
  const auto in = initialFromBits<ws::G1Initial>(rec::kInitial);
  return runControllerTicks<Ctrl, Rec>(
      r, controller, in,
      [](Ctrl& c, const ws::G1Initial& i) {
        ws::g1Configure<keel::g1::OpFrame>(c, i);
        if constexpr (std::is_same<KEEL_WBC_SCALAR, float>::value) ws::floatSettings(c);
      },
      [](Ctrl& c, const ws::G1Initial& i, int k) { ws::g1Schedule<keel::g1::OpFrame>(c, i, k); }, KEEL_WBC_TAU_TOL);
}

}  // namespace keel::firmware
