// Image `qp`: the G1 WBC QP fixtures alone (see qp_fixtures.cpp).
#include "replay.hpp"

namespace keel::firmware {
int runQpFixtures(Replay& r);
int runWorkload(Replay& r) { return runQpFixtures(r); }
}  // namespace keel::firmware
