// keel-sim's G1 controller (G1SelectableController, controllers.hpp) with the formulation fixed at
// construction: the formulation tests and the allocation test tick one formulation at a time
// through the one compiled copy of all five.
#pragma once

#include "controllers.hpp"

namespace keel::test {

/// G1SelectableController with formulation.kind = K; policy() is that formulation's policy object.
template <keel::wbc::FormulationKind K>
struct G1FormulationController : G1SelectableController {
  G1FormulationController() { formulation.kind = K; }
  auto& policy() {
    if constexpr (K == keel::wbc::FormulationKind::kHierarchical) return formulation.hqp;
    else if constexpr (K == keel::wbc::FormulationKind::kWbic) return formulation.wbic;
    else if constexpr (K == keel::wbc::FormulationKind::kWblc) return formulation.wblc;
    else return formulation.momentum;
  }
};

}  // namespace keel::test
