// Image `tron1`: the generated TRON1 dynamics (update() on 4 recorded states).
// (No TRON1 QP fixtures exist in ../shared/qp.)
#include "tron1_dynamics.hpp"
#include "dynamics_ticks.hpp"
#include "replay.hpp"

namespace keel::firmware {
namespace {

struct TRON1 {
  using Data = keel::tron1::Data<double>;
  using Q = keel::tron1::ConfigVector<double>;
  using V = keel::tron1::TangentVector<double>;
  static constexpr int kNq = keel::tron1::kNq;
  static constexpr int kNv = keel::tron1::kNv;
  static constexpr int kNj = keel::tron1::kNj;
  static constexpr int kNumFrames = keel::tron1::OpFrame::kCount;
  static double totalMass() { return keel::tron1::kTotalMass; }
  static double lower(int j) { return keel::tron1::kPosLower[j]; }
  static double upper(int j) { return keel::tron1::kPosUpper[j]; }
  static void update(Data& d, const Q& q, const V& v) { keel::tron1::update(d, q, v); }
};
static_assert(keel::tron1::kFloatingBase && TRON1::kNq == TRON1::kNj + 7, "floating-base layout expected");

TRON1::Data data;  // static workspace (.bss)

}  // namespace

int runWorkload(Replay& r) {
  const int s_dyn = runDynamicsTicks<TRON1, 4>(r, data, 1213u);
  return s_dyn;
}

}  // namespace keel::firmware
