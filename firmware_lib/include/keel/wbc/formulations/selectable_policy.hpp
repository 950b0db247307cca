// A policy that holds every formulation and runs the one selected at run time (per robot or per
// behaviour; no virtual call: a switch). DirectForce only (the hierarchical QP, WBIC and WBLC
// need it; the momentum-based policy uses its own edge-cone variables). Memory is the sum of the
// five policies (the hierarchical QP's level QPs dominate), so keep the controller in static
// storage. Switching takes effect at the next tick; each policy keeps its own warm start.
#pragma once

#include <cstring>

#include "keel/wbc/formulations/hierarchical_policy.hpp"
#include "keel/wbc/formulations/momentum_policy.hpp"
#include "keel/wbc/formulations/wbic_policy.hpp"
#include "keel/wbc/formulations/wblc_policy.hpp"
#include "keel/wbc/formulations/weighted_policy.hpp"

namespace keel::wbc {

enum class FormulationKind : unsigned char { kWeighted = 0, kHierarchical, kWbic, kWblc, kMomentum };

inline const char* toString(FormulationKind k) {
  switch (k) {
    case FormulationKind::kWeighted: return "weighted";
    case FormulationKind::kHierarchical: return "hqp";
    case FormulationKind::kWbic: return "wbic";
    case FormulationKind::kWblc: return "wblc";
    case FormulationKind::kMomentum: return "momentum";
  }
  return "unknown";
}

/// Parses weighted|hqp|wbic|wblc|momentum. False (and k unchanged) for anything else.
inline bool parseFormulation(const char* name, FormulationKind& k) {
  for (int i = 0; i <= int(FormulationKind::kMomentum); ++i)
    if (std::strcmp(name, toString(FormulationKind(i))) == 0) {
      k = FormulationKind(i);
      return true;
    }
  return false;
}

template <class Traits>
class SelectablePolicy {
 public:
  FormulationKind kind = FormulationKind::kWeighted;
  WeightedPolicy<Traits> weighted;
  HierarchicalPolicy<Traits> hqp;
  WbicPolicy<Traits> wbic;
  WblcPolicy<Traits> wblc;
  MomentumPolicy<Traits> momentum;

  template <class Ctrl, class VecV, class Output>
  ControllerStatus solve(const Ctrl& c, const VecV& v, Output& out) {
    switch (kind) {
      case FormulationKind::kHierarchical: return hqp.solve(c, v, out);
      case FormulationKind::kWbic: return wbic.solve(c, v, out);
      case FormulationKind::kWblc: return wblc.solve(c, v, out);
      case FormulationKind::kMomentum: return momentum.solve(c, v, out);
      default: return weighted.solve(c, v, out);
    }
  }
};

}  // namespace keel::wbc
