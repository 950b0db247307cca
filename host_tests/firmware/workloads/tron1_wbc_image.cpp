// Image `tron1_wbc` (S = double) / `tron1_wbc_f32` (KEEL_WBC_SCALAR=float): 300 full TRON1 controller
// ticks on states recorded in the Simbody closed loop (recorded/tron1_ticks.hpp: 2 cm lateral CoM
// shift on the two point feet), wbc_ticks.hpp.
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <type_traits>
#include <keel/wbc/robots/tron1.hpp>

#include "tron1_ticks.hpp"
#include "replay.hpp"
#include "wbc_ticks.hpp"

namespace keel::firmware {
namespace {

namespace ws = wbc_schedule;
namespace rec = recorded::tron1;
using Ctrl = keel::wbc::Controller<keel::wbc::Tron1Robot, keel::qp::Solver, keel::wbc::DirectForce, KEEL_WBC_SCALAR>;
using Rec = Recording<rec::kFirstTick, rec::kTicks, rec::kTauStride, rec::kFallbackTicks, rec::kQ, rec::kV, rec::kTau>;

Ctrl controller;  // static (.bss): Data, Problem, Solver workspaces

}  // namespace

int runWorkload(Replay& r) {
  const auto in = initialFromBits<ws::Tron1Initial>(rec::kInitial);
  return runControllerTicks<Ctrl, Rec>(
      r, controller, in,
      [](Ctrl& c, const ws::Tron1Initial& i) {
        ws::tron1Configure<keel::tron1::OpFrame>(c, i);
        if constexpr (std::is_same<KEEL_WBC_SCALAR, float>::value) ws::floatSettings(c);
      },
      [](Ctrl& c, const ws::Tron1Initial& i, int k) { ws::tron1Schedule(c, i, k); }, KEEL_WBC_TAU_TOL);
}

}  // namespace keel::firmware
