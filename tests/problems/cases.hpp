#pragma once
// Dimensional cases shared by the solver tests (practice 9 of STYLE-ANCHORS.md).
#include <cmath>
#include <string>
#include "io/case_file.hpp"
#include "model/asymptotes.hpp"
#include "model/case.hpp"
#include "model/model.hpp"
#include "path/equilibrium_solver.hpp"

namespace afm::testcases {

/// A soft lipid-like shell: chi = 0.2 N/m, kb = 5e-16 N m, R0 = 2 um (kb^ = 6.3e-4).
inline model::Case soft_shell(model::LawKind law = model::LawKind::NeoHookean) {
  model::Case c;
  c.name = "soft";
  c.shell.radius = 2e-6;
  c.shell.law = law;
  c.shell.area_dilatation_modulus = 0.2;
  c.shell.bending_modulus = 5e-16;
  c.shell.poisson_ratio = 0.5;
  c.cantilever.potential = model::PotentialKind::AttractiveRepulsive;
  c.cantilever.w0 = 1e-4;
  c.cantilever.delta_a = 50e-9;
  c.substrate = c.cantilever;
  c.run.max_deformation = 200e-9;
  return c;
}

/// A polymer shell with kb^ chosen through h/R0 (eqn 10), isobaric gas, weak short-ranged
/// repulsion: the Reissner setting of eqn (13).
inline model::Case reissner_shell(double kb_hat, double W0_hat = 1e-6, double dA_hat = 2e-3) {
  model::Case c;
  c.name = "reissner";
  const double R0 = 5e-6, nu = 0.5;
  const double h = R0 * model::asymptotes::thickness_from_kb_hat(kb_hat, nu);
  const double E = 1e8;
  c.shell.radius = R0;
  c.shell.law = model::LawKind::NeoHookean;
  c.shell.youngs_modulus = E;
  c.shell.thickness = h;
  c.shell.poisson_ratio = nu;
  c.fluid.polytropic_exponent = 0.0;
  c.cantilever.potential = model::PotentialKind::AttractiveRepulsive;
  c.cantilever.w0 = W0_hat * E * h;
  c.cantilever.delta_a = dA_hat * R0;
  c.substrate = c.cantilever;
  return c;
}

/// The case's model with both walls' potentials switched off (the free sphere).
inline model::Model without_walls(model::Case c) {
  c.cantilever.potential = model::PotentialKind::None;
  c.substrate.potential = model::PotentialKind::None;
  return model::make_model(c);
}

/// Control holding the cantilever at z_cs.
inline path::Control at(double zcs) { return {path::ControlKind::CantileverPosition, zcs}; }

/// cases/<stem>.toml of this repository.
inline model::Case repo_case(const std::string& stem) {
  return io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
}

/// The Definity bubble of Fig. 7, its curve ending at max_def [m].
inline model::Case definity(double max_def) {
  model::Case c = repo_case("definity_fig7");
  c.run.max_deformation = max_def;
  return c;
}

} // namespace afm::testcases
