// Entry point of every Keel firmware image: run the compiled-in workload once and report.
#include "replay.hpp"

#ifndef KEEL_REPLAY_IMAGE
#error "KEEL_REPLAY_IMAGE (the image name) must be defined by the build"
#endif

int main() {
  keel::firmware::Replay r(KEEL_REPLAY_IMAGE);
  const int status = keel::firmware::runWorkload(r);
  return r.finish(status);
}
