// keel_dynamics_count: calls one generated G1 function N times on random states, for
// instruction counting with callgrind (repeatable on a loaded machine, unlike timings):
//   valgrind --tool=callgrind --toggle-collect='*keel::g1::rnea<double>(*' \
//       build/host_tests/bench/keel_dynamics_count rnea 200
// then instructions per call = collected Ir / N.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "cli_number.hpp"
#include "g1_dynamics.hpp"
#include "robot_traits.hpp"

namespace {
KEEL_ROBOT_TRAITS(G1, g1);
// The 4-frame set of the frameJacobians4 benchmark: both feet (sole centres), both hands.
const keel::g1::OpFrame::Id kFeetHands[4] = {keel::g1::OpFrame::left_sole, keel::g1::OpFrame::right_sole,
                                             keel::g1::OpFrame::left_hand, keel::g1::OpFrame::right_hand};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s FUNCTION N\n", argv[0]);
    return 64;
  }
  const char* fn = argv[1];
  int n = 0;
  if (!keel::test::wholeArg("keel_dynamics_count", "N", argv[2], 1, 10000000, n)) return 64;
  using R = G1;
  keel::test::RandomStates<R> rs(2024);
  std::vector<R::Q> qs;
  std::vector<R::V> vs, as;
  for (int i = 0; i < n; ++i) {
    qs.push_back(rs.q());
    vs.push_back(rs.v(2.0));
    as.push_back(rs.v(5.0));
  }
  auto d = std::make_unique<R::Data<double>>();
  R::V tau = R::V::Zero();
  double sink = 0;
  for (int i = 0; i < n; ++i) {
    const auto& q = qs[i];
    const auto& v = vs[i];
    const auto& a = as[i];
    if (!std::strcmp(fn, "rnea")) keel::g1::rnea(*d, q, v, a, tau);
    else if (!std::strcmp(fn, "nonLinearEffects")) keel::g1::nonLinearEffects(*d, q, v);
    else if (!std::strcmp(fn, "gravity")) keel::g1::gravity(*d, q);
    else if (!std::strcmp(fn, "crba")) keel::g1::crba(*d, q);
    else if (!std::strcmp(fn, "forwardKinematics")) keel::g1::forwardKinematics(*d, q);
    else if (!std::strcmp(fn, "frameJacobians")) keel::g1::frameJacobians(*d, q);
    else if (!std::strcmp(fn, "frameJacobianDrifts")) keel::g1::frameJacobianDrifts(*d, q, v);
    else if (!std::strcmp(fn, "centerOfMass")) keel::g1::centerOfMass(*d, q);
    else if (!std::strcmp(fn, "centerOfMassDrift")) keel::g1::centerOfMassDrift(*d, q, v);
    else if (!std::strcmp(fn, "centroidalMomentum")) keel::g1::centroidalMomentum(*d, q, v);
    else if (!std::strcmp(fn, "centroidalMap")) keel::g1::centroidalMap(*d, q);
    else if (!std::strcmp(fn, "update")) keel::g1::update(*d, q, v);
    else if (!std::strcmp(fn, "frameJacobiansOf")) keel::g1::frameJacobiansOf(*d, q, kFeetHands, 4);
    else if (!std::strcmp(fn, "frameJacobianDriftsOf")) keel::g1::frameJacobianDriftsOf(*d, q, v, kFeetHands, 4);
    else {
      std::fprintf(stderr, "unknown function %s\n", fn);
      return 64;
    }
    sink += tau[6] + d->M(6, 6) + d->nle[6] + d->J[0](0, 6) + d->Ag(0, 6) + d->com[0];
  }
  std::printf("%g\n", sink);
  return 0;
}
