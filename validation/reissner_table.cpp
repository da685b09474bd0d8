// Regenerates the Reissner table of docs/validation.md: the initial slope of F against the
// per-pole deformation over eqn (13a), 8 sqrt(chi kb) / R0, for kb^ from 1e-6 to 1e-2, with
// (a) a weak short-ranged repulsion (eqn 1, deltaA = h/300, W0^ = 0.3 deltaA^ sqrt(kb^): the film's
// pressure scale 4 W0/deltaA then matches the flat contact's pressure ~ 1.3 sqrt(kb^)) and (b) the paper's
// kind of attractive-repulsive film (W0^ = 1e-4, deltaA = 0.01 R0).
// Slopes r1, r2 over Delta in [0.025 h, 0.05 h] and [0.05 h, 0.1 h]; r0 = (sqrt2 r1 - r2)/(sqrt2 - 1)
// extrapolates to Delta -> 0 (the flat-plate correction goes like sqrt(Delta/h)).
//   build/validation/reissner_table
#include <cmath>
#include <cstdio>
#include "analysis/slope_fit.hpp"
#include "model/asymptotes.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "shooting/multiple_shooting.hpp"

using namespace afm;
namespace as = afm::model::asymptotes;

namespace {
model::Case shell(double kb_hat, double W0_hat, double dA_hat) {
  model::Case c;
  const double R0 = 5e-6, nu = 0.5, E = 1e8;
  const double h = R0 * as::thickness_from_kb_hat(kb_hat, nu);
  c.shell.radius = R0;
  c.shell.youngs_modulus = E;
  c.shell.thickness = h;
  c.shell.poisson_ratio = nu;
  c.fluid.polytropic_exponent = 0.0;
  c.cantilever.w0 = W0_hat * E * h;
  c.cantilever.delta_a = dA_hat * R0;
  c.substrate = c.cantilever;
  return c;
}

void row(double kb, double W0, double dA_over_h, double dA_abs) {
  const double h = as::thickness_from_kb_hat(kb, 0.5); // h / R0 of shell()
  const double dA = dA_abs > 0 ? dA_abs : dA_over_h * h;
  const model::Case c = shell(kb, W0, dA);
  const model::Model m = model::make_model(c);
  shooting::ShootingSettings s;
  s.integrator = "odeint";
  s.max_pole_deformation = 0.1 * h;
  shooting::ShootingSolver solver(m, s);
  path::PathSettings ps;
  ps.max_deformation = 0.2 * h;
  ps.points = 40;
  const path::ForceCurve curve = path::trace_curve(solver, m, ps);
  const double k = as::reissner_13a(kb, 1.0); // dF^/dDelta^ of eqn (13a)
  const double r1 = analysis::slope_per_pole(curve, 0.025 * h, 0.05 * h) / k, r2 = analysis::slope_per_pole(curve, 0.05 * h, 0.1 * h) / k;
  const double r0 = (std::sqrt(2.0) * r1 - r2) / (std::sqrt(2.0) - 1.0);
  std::printf("| %.0e | %.3g | %.2g | %.3g | %.4f | %.4f | %.4f | %s |\n", kb, h, W0, dA, r2, r1, r0,
              curve.complete ? "" : curve.reason.c_str());
  std::fflush(stdout);
}
} // namespace

int main() {
  std::printf("| kb^ | h/R0 | W0^ | deltaA/R0 | slope ratio, Delta in [0.05, 0.1] h | [0.025, 0.05] h | extrapolated to 0 | note |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (double kb : {1e-6, 1e-5, 1e-4, 1e-3, 1e-2})
    row(kb, 0.3 * as::thickness_from_kb_hat(kb, 0.5) / 300.0 * std::sqrt(kb), 1.0 / 300.0, 0.0);
  for (double kb : {1e-6, 1e-5, 1e-4, 1e-3, 1e-2}) row(kb, 1e-4, 0.0, 1e-2);
}
