// Image `g1`: the generated G1 dynamics (update() on 4 recorded states), then the G1 WBC QP
// fixtures (qp_fixtures.cpp). Until the controller lands, these are the two halves of a tick.
#include "g1_dynamics.hpp"
#include "dynamics_ticks.hpp"
#include "replay.hpp"

namespace keel::firmware {
namespace {

struct G1 {
  using Data = keel::g1::Data<double>;
  using Q = keel::g1::ConfigVector<double>;
  using V = keel::g1::TangentVector<double>;
  static constexpr int kNq = keel::g1::kNq;
  static constexpr int kNv = keel::g1::kNv;
  static constexpr int kNj = keel::g1::kNj;
  static constexpr int kNumFrames = keel::g1::OpFrame::kCount;
  static double totalMass() { return keel::g1::kTotalMass; }
  static double lower(int j) { return keel::g1::kPosLower[j]; }
  static double upper(int j) { return keel::g1::kPosUpper[j]; }
  static void update(Data& d, const Q& q, const V& v) { keel::g1::update(d, q, v); }
};
static_assert(keel::g1::kFloatingBase && G1::kNq == G1::kNj + 7, "floating-base layout expected");

G1::Data data;  // static workspace (.bss)

}  // namespace

int runQpFixtures(Replay& r);
int runWorkload(Replay& r) {
  const int s_dyn = runDynamicsTicks<G1, 4>(r, data, 2026u);
  const int s_qp = runQpFixtures(r);
  return s_dyn != 0 ? s_dyn : s_qp;
}

}  // namespace keel::firmware
