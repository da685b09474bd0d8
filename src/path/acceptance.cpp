#include "path/acceptance.hpp"

#include <cmath>

namespace afm::path {

bool acceptable(const Observables& o, const model::Model& m, std::string& why) {
  const double vals[] = {o.force, o.force_equator, o.overpressure, o.volume, o.total_energy(), o.z_cs};
  for (double v : vals)
    if (!std::isfinite(v)) { why = "non-finite observable"; return false; }
  if (m.cantilever.potential.regularised(o.min_gap)) {
    why = "the film at the cantilever thinned into the regularised zone of the potential (gap " +
          std::to_string(o.min_gap) + " R0)";
    return false;
  }
  if (m.substrate.potential.regularised(o.substrate_min_gap)) {
    why = "the film at the substrate thinned into the regularised zone of the potential (gap " +
          std::to_string(o.substrate_min_gap) + " R0 at r = " + std::to_string(o.substrate_min_gap_r) + " R0)";
    return false;
  }
  return true;
}

} // namespace afm::path
