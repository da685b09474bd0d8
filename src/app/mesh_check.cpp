#include "app/mesh_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "fem/fem_solver.hpp"

namespace afm::app {

std::string check_fem_mesh(const path::EquilibriumSolver& solver, const model::Model& m, const std::string& option) {
  const auto* fem = dynamic_cast<const fem::FemSolver*>(&solver);
  if (!fem || fem->breaks().size() < 2) return "";
  const auto& x = fem->breaks();
  const double h = M_PI * std::max(x[1] - x[0], x[x.size() - 1] - x[x.size() - 2]); // xi = s0 / pi
  double length = std::pow(m.bending.kb, 0.25);
  const char* what = "bending length kb^(1/4) R0";
  for (const auto* p : {&m.cantilever.potential, &m.substrate.potential}) {
    if (p->kind != model::PotentialKind::AttractiveRepulsive) continue;
    const double film = std::sqrt(2.0 * p->dA);
    if (film < length) length = film, what = "film reach sqrt(2 deltaA R0)";
  }
  const double per = length / h;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: %d FEM elements give %.2f pole elements per %s (%.3g nm; pole element %.3g nm)", option.c_str(),
                fem->elements(), per, what, length * m.scales.length * 1e9, h * m.scales.length * 1e9);
  const int needed = static_cast<int>(std::ceil(fem->elements() * 1.5 / per));
  if (per < 0.75)
    throw std::invalid_argument(std::string(buf) + ": too coarse, forces would be off by 2% to 200%; use at least " +
                                std::to_string(needed) + " elements (or 0 for the default 400)");
  if (per < 1.5)
    return "warning: " + std::string(buf) + ": expect force errors up to about 1%; " + std::to_string(needed) +
           " elements or more resolve it";
  return "";
}

} // namespace afm::app
