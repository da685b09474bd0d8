// The B-spline FEM (issue 4), fast checks: the basis, the hyper-dual numbers against the core's
// laws, the unloaded sphere, Laplace, and the exact Jacobian against finite differences.
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include "fem/bspline.hpp"
#include "fem/fem_solver.hpp"
#include "fem/hyper_dual.hpp"
#include "io/case_file.hpp"
#include "model/model.hpp"
#include "problems/cases.hpp"
#include "problems/fem_jacobian.hpp"

using namespace afm;
using testcases::at;
using testcases::without_walls;

namespace {
fem::FemSettings coarse(int elements) {
  fem::FemSettings s;
  s.elements = elements;
  return s;
}
} // namespace

TEST(FemBasis, PartitionOfUnityAndDerivatives) {
  const auto x = fem::graded_breaks({40, 6.9e-4, 0.024, 0.1, 0.0});
  ASSERT_EQ(x.size(), 41u);
  fem::CubicBSpline b(x);
  for (double xi : {0.0, 1e-3, 0.1, 0.37, 0.5, 0.93, 1.0}) {
    const int e = b.element_of(xi);
    double v[3][4];
    b.eval(e, xi, v);
    double s0 = 0, s1 = 0, s2 = 0;
    for (int k = 0; k < 4; ++k) { s0 += v[0][k]; s1 += v[1][k]; s2 += v[2][k]; }
    EXPECT_NEAR(s0, 1.0, 1e-14);
    EXPECT_NEAR(s1, 0.0, 1e-10);
    EXPECT_NEAR(s2, 0.0, 1e-7);
    // derivatives against central differences inside the element
    if (xi > x[static_cast<size_t>(e)] + 1e-5 && xi < x[static_cast<size_t>(e) + 1] - 1e-5) {
      const double h = 1e-6;
      double vp[3][4], vm[3][4];
      b.eval(e, xi + h, vp);
      b.eval(e, xi - h, vm);
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(v[1][k], (vp[0][k] - vm[0][k]) / (2 * h), 1e-5 * (1 + std::abs(v[1][k])));
        EXPECT_NEAR(v[2][k], (vp[1][k] - vm[1][k]) / (2 * h), 1e-4 * (1 + std::abs(v[2][k])));
      }
    }
  }
}

TEST(FemHyperDual, LawsSecondDerivativesMatchFiniteDifferences) {
  // W(l1, l2) of every law and the 4-2 potential through the hyper-dual type, against
  // central differences of the double versions.
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  const model::Model m = model::make_model(c);
  using HD = fem::HyperDual<2>;
  for (auto law : {model::LawKind::NeoHookean, model::LawKind::MooneyRivlin, model::LawKind::Skalak,
                   model::LawKind::Hookean}) {
    model::MembraneLaw L = m.law;
    L.kind = law;
    const double a = 1.07, b = 0.96, h = 1e-4;
    const HD W = L.energy(HD::variable(a, 0), HD::variable(b, 1));
    auto f = [&](double x, double y) { return L.energy(x, y); };
    EXPECT_NEAR(W.v, f(a, b), 1e-15);
    EXPECT_NEAR(W.g[0], L.dW_dl1(a, b), 1e-12);
    const double fxx = (f(a + h, b) - 2 * f(a, b) + f(a - h, b)) / (h * h);
    const double fxy = (f(a + h, b + h) - f(a + h, b - h) - f(a - h, b + h) + f(a - h, b - h)) / (4 * h * h);
    EXPECT_NEAR(W.hess(0, 0), fxx, 1e-6);
    EXPECT_NEAR(W.hess(0, 1), fxy, 1e-6);
    EXPECT_NEAR(W.hess(1, 0), fxy, 1e-6);
  }
  using H1 = fem::HyperDual<1>;
  const auto& pot = m.cantilever.potential;
  for (double d : {0.1 * pot.dA, 0.8 * pot.dA, 1.3 * pot.dA, 4.0 * pot.dA}) {
    const H1 w = pot.energy(H1::variable(d, 0));
    EXPECT_NEAR(w.g[0], pot.slope(d), 1e-9 * std::abs(pot.slope(d)) + 1e-15);
    const double hh = 1e-6 * pot.dA;
    const double d2 = (pot.slope(d + hh) - pot.slope(d - hh)) / (2 * hh);
    EXPECT_NEAR(w.hess(0, 0), d2, 1e-5 * std::abs(d2));
  }
}

TEST(FemSphere, UnloadedStaysASphere) {
  for (auto law : {model::LawKind::NeoHookean, model::LawKind::MooneyRivlin, model::LawKind::Skalak}) {
    auto c = testcases::soft_shell(law);
    c.shell.mooney_rivlin_b = 0.5;
    const model::Model m = without_walls(c);
    fem::FemSolver solver(m, coarse(240));
    Eigen::VectorXd u = solver.sphere_guess(at(2.5));
    // start from a perturbed shape: a 2 % radial bulge and a shifted pressure
    for (Eigen::Index i = 0; i + 2 < u.size(); i += 2) u(i) *= 1.02;
    u(solver.index_p()) = 1e-3;
    const auto s = solver.solve(at(2.5), u);
    ASSERT_TRUE(s.ok) << s.message;
    const auto o = solver.observe(u);
    // a pointwise second derivative at the end of a cubic spline: O(h^2), 1.4e-5 here
    EXPECT_NEAR(o.pole_curvature, 1.0, 5e-5);
    EXPECT_NEAR(o.volume, 4.0 * M_PI / 3.0, 1e-9);
    EXPECT_NEAR(o.z_pole, 2.25, 1e-7);
    EXPECT_NEAR(o.W_stretch + o.W_bend, 0.0, 1e-10);
    EXPECT_NEAR(o.force, 0.0, 1e-12);
    EXPECT_NEAR(o.overpressure, 0.0, 1e-9);
    const auto pr = solver.profile(u);
    double worst = 0;
    for (size_t i = 0; i < pr.s0.size(); ++i)
      worst = std::max(worst, std::abs(std::hypot(pr.r[i], pr.z[i] - 1.25) - 1.0));
    EXPECT_LT(worst, 1e-6);
  }
}

TEST(FemSphere, SurfaceTensionBalancesTheReferenceOverpressure) {
  auto c = testcases::soft_shell();
  c.shell.surface_tension = 0.05; // gamma^ = 0.25
  const model::Model m = without_walls(c);
  fem::FemSolver solver(m, coarse(240));
  Eigen::VectorXd u = solver.sphere_guess(at(2.5));
  u(solver.index_p()) = 0.3;
  const auto s = solver.solve(at(2.5), u);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_NEAR(u(solver.index_p()), 2.0 * m.gamma, 1e-9); // Laplace, P_G - P_A = 2 gamma / R0
  const auto o = solver.observe(u);
  EXPECT_NEAR(o.volume, 4.0 * M_PI / 3.0, 1e-7);
  EXPECT_NEAR(o.W_surface, m.gamma * 4.0 * M_PI, 1e-8);
}

TEST(FemSphere, PressurisedSphereSatisfiesLaplace) {
  for (auto fluid : {model::FluidKind::Gas, model::FluidKind::Liquid}) {
    auto c = testcases::soft_shell();
    c.fluid.polytropic_exponent = 0.0; // isobaric: the overpressure is P0 - PA
    c.fluid.kind = fluid;
    model::Model m = without_walls(c);
    const double dp = 0.05;
    m.fluid.P0 = m.fluid.PA + dp;
    fem::FemSolver solver(m, coarse(240));
    Eigen::VectorXd u = solver.sphere_guess(at(3.0));
    if (fluid == model::FluidKind::Liquid) { // the liquid: V0 of a sphere inflated to lambda
      // nothing to inflate: V = V0 holds the rest sphere with p = 0
      const auto s = solver.solve(at(3.0), u);
      ASSERT_TRUE(s.ok) << s.message;
      EXPECT_NEAR(u(solver.index_p()), 0.0, 1e-9);
      continue;
    }
    const auto s = solver.solve(at(3.0), u);
    ASSERT_TRUE(s.ok) << s.message;
    const auto o = solver.observe(u);
    const double lam = std::cbrt(o.volume / (4.0 * M_PI / 3.0));
    const double tau = m.law.tension_s(lam, lam);
    EXPECT_GT(lam, 1.0);
    EXPECT_NEAR(dp, 2.0 * tau / lam, 1e-8);
    EXPECT_NEAR(o.pole_curvature, 1.0 / lam, 5e-5); // O(h^2), see above
  }
}

TEST(FemJacobian, MatchesFiniteDifferencesInContact) {
  // A deformed state in contact with both walls (Definity, 4-2 potential, gas): take a few
  // Newton-converged steps towards a compressed state, then compare J with central
  // differences of F column by column, for every control kind.
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  for (auto fluid : {model::FluidKind::Gas, model::FluidKind::Liquid}) {
    c.fluid.kind = fluid;
    const model::Model m = model::make_model(c);
    fem::FemSolver solver(m, coarse(40));
    const double dA = m.cantilever.potential.dA;
    Eigen::VectorXd u = solver.sphere_guess({path::ControlKind::PoleGap, 1.2 * dA});
    ASSERT_TRUE(solver.solve({path::ControlKind::PoleGap, 1.2 * dA}, u).ok);
    testcases::perturb_fem_state(solver, u);
    for (auto kind : {path::ControlKind::CantileverPosition, path::ControlKind::PoleGap, path::ControlKind::PoleHeight}) {
      const auto chk = testcases::fem_jacobian_vs_fd(solver, {kind, 0.5}, u);
      ASSERT_TRUE(chk.evaluated);
      std::printf("fluid %d control %d: max |J - J_fd| = %.2e (max |J| = %.2e)\n", static_cast<int>(fluid),
                  static_cast<int>(kind), chk.worst, chk.scale);
      EXPECT_LT(chk.worst, 1e-6 * chk.scale);
    }
  }
}
