// Parameter derivatives of the force curve (issue 9 item 7): the implicit-function-theorem
// derivatives of sim::curve_derivatives against a central difference of two curves, each
// solved exactly at the same Delta_C (analysis::solve_at_delta_c), for both solvers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis/curve_compare.hpp"
#include "problems/cases.hpp"
#include "sim/case_keys.hpp"
#include "sim/curve_derivatives.hpp"
#include "sim/solver_factory.hpp"

namespace afm {
namespace {

struct Traced {
  std::unique_ptr<model::Model> m;
  std::unique_ptr<path::EquilibriumSolver> solver;
  path::ForceCurve curve;
};

Traced trace(const model::Case& c, bool pole_to_pole) {
  Traced t;
  t.m = std::make_unique<model::Model>(model::make_model(c));
  nlohmann::json ignored;
  t.solver = sim::make_solver(*t.m, c, ignored, pole_to_pole);
  path::PathSettings ps;
  ps.max_deformation = c.run.max_deformation / t.m->scales.length;
  ps.points = c.run.points;
  ps.solver_for = sim::homotopy_solvers(c);
  t.curve = path::trace_curve(*t.solver, *t.m, ps);
  return t;
}

/// dF/dkey [SI] at the base curve's Delta_C values from curves solved exactly there: a central
/// difference, or one-sided of second order where p - h is not allowed (nu = 0.5: p, p - h, p - 2h).
std::vector<double> curve_difference(const model::Case& c, const std::string& key, const std::vector<double>& delta_c_si,
                                     double rel, bool pole_to_pole) {
  const double p = sim::get_key(c, key);
  const bool central = !(key == "poisson_ratio" && p + rel * std::abs(p) > 0.5);
  const double h = central ? rel * std::abs(p) : -rel * std::abs(p);
  const std::vector<double> values = central ? std::vector<double>{p + h, p - h} : std::vector<double>{p, p + h, p + 2 * h};
  std::vector<std::vector<double>> F(values.size());
  for (std::size_t side = 0; side < values.size(); ++side) {
    model::Case q = c;
    sim::set_key(q, key, values[side]);
    Traced t = trace(q, pole_to_pole);
    EXPECT_TRUE(t.curve.complete) << t.curve.reason;
    for (double d : delta_c_si) {
      const analysis::ExactSolve ex = analysis::solve_at_delta_c(*t.solver, t.curve, d / t.m->scales.length, t.m.get());
      EXPECT_TRUE(ex.ok) << ex.how;
      F[side].push_back(ex.obs.force * t.m->scales.force());
    }
  }
  std::vector<double> d;
  for (std::size_t i = 0; i < delta_c_si.size(); ++i)
    d.push_back(central ? (F[0][i] - F[1][i]) / (2 * h) : (-3 * F[0][i] + 4 * F[1][i] - F[2][i]) / (2 * h));
  return d;
}

void check_keys(const model::Case& c, const std::vector<std::string>& keys) {
  const bool p2p = sim::derivatives_need_pole_to_pole(c, keys);
  Traced base = trace(c, p2p);
  ASSERT_TRUE(base.curve.complete) << base.curve.reason;
  const sim::CurveDerivatives d = sim::curve_derivatives(c, *base.solver, base.curve, keys);
  double fmax = 0;
  for (const auto& p : base.curve.points) fmax = std::max(fmax, std::abs(p.obs.force * base.m->scales.force()));
  // Every third point past the first, to keep the reference curves' exact solves few.
  std::vector<std::size_t> idx;
  std::vector<double> delta;
  for (std::size_t i = 2; i < base.curve.points.size(); i += 3) {
    idx.push_back(i);
    delta.push_back(base.curve.points[i].delta_c * base.m->scales.length);
  }
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::vector<double> ref = curve_difference(c, keys[k], delta, 1e-3, p2p);
    const double p = sim::get_key(c, keys[k]);
    double worst = 0;
    for (std::size_t j = 0; j < idx.size(); ++j) {
      const double ifd = d.dforce[k][idx[j]];
      // relative 1e-4 where the change of F over a 1 % change of p is above 1e-3 of F_max
      if (std::abs(ref[j] * p) * 0.01 < 1e-3 * fmax * 0.01) continue;
      const double rel = std::abs(ifd - ref[j]) / std::abs(ref[j]);
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-4) << c.name << " " << keys[k] << " at Delta_C = " << delta[j] << ": IFT " << ifd
                           << " vs curves " << ref[j];
    }
    std::printf("%s %s: worst relative difference %.2e over %zu points\n", c.name.c_str(), keys[k].c_str(), worst,
                idx.size());
  }
}

TEST(CurveDerivatives, LipidShellShooting) {
  model::Case c = testcases::soft_shell();
  c.run.points = 20;
  c.run.max_deformation = 120e-9;
  check_keys(c, {"area_dilatation_modulus", "bending_modulus", "w0", "radius"});
}

TEST(CurveDerivatives, LipidShellFem) {
  model::Case c = testcases::soft_shell();
  c.run.solver = model::SolverKind::Fem;
  c.run.points = 20;
  c.run.max_deformation = 120e-9;
  check_keys(c, {"area_dilatation_modulus", "bending_modulus", "cantilever.w0"});
}

TEST(CurveDerivatives, PolymerThroughBucklingShooting) {
  model::Case c = testcases::repo_case("teaching_pogorelov");
  c.run.points = 40;
  c.run.integrator = "odeint";
  check_keys(c, {"youngs_modulus", "thickness", "poisson_ratio", "delta_a"});
}

TEST(CurveDerivatives, CapsuleUnderASphereShooting) {
  model::Case c = testcases::repo_case("pla_fig10_R2");
  c.run.points = 20;
  c.run.integrator = "odeint";
  c.run.max_deformation = 0.4e-6;
  check_keys(c, {"youngs_modulus", "tip_radius", "substrate.w0"});
}

} // namespace
} // namespace afm
