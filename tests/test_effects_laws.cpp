// The physical effects' laws in the shared core (issue 12 step 2; docs/effects.md):
// elasto-plastic bending (bending.hpp), pre-stretch (membrane_laws.hpp), drainage
// (fluid.hpp), and what make_model makes of [effects]; the unloaded pre-stretched sphere
// obeys Laplace's law with the shooting solver.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fem/hyper_dual.hpp"
#include "model/dual.hpp"
#include "model/model.hpp"
#include "problems/cases.hpp"
#include "shooting/multiple_shooting.hpp"

using namespace afm;
using model::BendingLaw;

namespace {

BendingLaw plastic_law(double m_p, double nu = 0.3) {
  BendingLaw b;
  b.kb = 1e-5;
  b.nu = nu;
  b.m_p = m_p;
  return b;
}

} // namespace

TEST(PlasticBending, SeriesAndClosedFormAgreeWhereTheySwitch) {
  for (double y : {0.0899999, 0.09, 0.0900001, 0.05, 0.2}) {
    const double x = std::sqrt(y);
    EXPECT_NEAR(model::plastic::lncosh_sqrt(y), std::log(std::cosh(x)), 1e-14 * std::log(std::cosh(x))) << y;
    EXPECT_NEAR(model::plastic::tanhc_sqrt(y), std::tanh(x) / x, 2e-15) << y;
  }
  EXPECT_EQ(model::plastic::lncosh_sqrt(0.0), 0.0);
  EXPECT_EQ(model::plastic::tanhc_sqrt(0.0), 1.0);
  EXPECT_NEAR(model::plastic::lncosh_sqrt(1e6), 1e3 - std::log(2.0), 1e-9); // no overflow
}

TEST(PlasticBending, MomentsAreTheEnergysDerivatives) {
  const BendingLaw b = plastic_law(2e-5);
  for (double Ks : {-3.0, -0.7, 0.0, 0.4, 2.5})
    for (double Kp : {-1.2, 0.0, 0.3, 1.9}) {
      const auto e = b.energy(Dual<2>::variable(Ks, 0), Dual<2>::variable(Kp, 1));
      EXPECT_NEAR(e.d[0], b.moment_s(Ks, Kp), 1e-14 * (1 + std::abs(e.d[0])) * b.m_p) << Ks << " " << Kp;
      EXPECT_NEAR(e.d[1], b.moment_phi(Ks, Kp), 1e-14 * (1 + std::abs(e.d[1])) * b.m_p) << Ks << " " << Kp;
      // the moment measure never exceeds m_p: m_s^2 + m_phi^2 - ... bounded through tanh
      EXPECT_LT(std::abs(b.moment_s(Ks, Kp)), b.m_p);
    }
}

TEST(PlasticBending, LargeYieldMomentIsElastic) {
  const BendingLaw el = plastic_law(std::numeric_limits<double>::infinity());
  const BendingLaw pl = plastic_law(1e3); // m_el / m_p ~ 1e-8
  EXPECT_FALSE(el.plastic());
  EXPECT_TRUE(pl.plastic());
  for (double Ks : {-2.0, 0.1, 1.5})
    for (double Kp : {-1.0, 0.5}) {
      EXPECT_NEAR(pl.energy(Ks, Kp), el.energy(Ks, Kp), 1e-12 * el.energy(Ks, Kp));
      EXPECT_NEAR(pl.moment_s(Ks, Kp), el.moment_s(Ks, Kp), 1e-12 * std::abs(el.moment_s(Ks, Kp)));
      EXPECT_NEAR(pl.moment_phi(Ks, Kp), el.moment_phi(Ks, Kp), 1e-12 * std::abs(el.moment_phi(Ks, Kp)));
    }
}

TEST(PlasticBending, RestSphereHasTheElasticHessian) {
  // At K = 0 the FEM's second derivatives must exist (sqrt(Q) has none): they are kb's.
  const BendingLaw b = plastic_law(1e-6, 0.4);
  using H = fem::HyperDual<2>;
  const H e = b.energy(H::variable(0.0, 0), H::variable(0.0, 1));
  EXPECT_TRUE(std::isfinite(e.hess(0, 0) + e.hess(0, 1) + e.hess(1, 1)));
  EXPECT_NEAR(e.hess(0, 0), b.kb, 1e-15);
  EXPECT_NEAR(e.hess(0, 1), b.nu * b.kb, 1e-15);
  EXPECT_NEAR(e.hess(1, 1), b.kb, 1e-15);
}

TEST(PlasticBending, ClosureInvertsTheMoment) {
  const BendingLaw b = plastic_law(1e-5);
  int checked = 0;
  for (double Ks : {-12.0, -6.0, -1.0, -0.05, 0.0, 1e-4, 0.3, 2.0, 9.0})
    for (double Kp : {-2.0, -0.3, 0.0, 0.8}) {
      const double ms = b.moment_s(Ks, Kp);
      double back = 0;
      ASSERT_TRUE(b.strain_s_for_moment(ms, Kp, back)) << Ks << " " << Kp;
      const double slope = b.dmoment_s_dKs(Ks, Kp);
      // the moment is recovered to rounding; K_s as well as the law's slope lets
      EXPECT_NEAR(b.moment_s(back, Kp), ms, 4e-16 * b.m_p + 1e-15 * std::abs(ms)) << Ks << " " << Kp;
      EXPECT_NEAR(back, Ks, 1e-14 * b.m_p / slope + 1e-12 * std::abs(Ks)) << Ks << " " << Kp;
      ++checked;
    }
  EXPECT_EQ(checked, 36);
  double Ks = 0;
  EXPECT_FALSE(b.strain_s_for_moment(1.0001 * b.m_p, 0.0, Ks)); // beyond what the law carries
  EXPECT_FALSE(b.strain_s_for_moment(-1.5 * b.m_p, 0.3, Ks));
}

TEST(PlasticBending, ClosureCarriesTheImplicitDerivatives) {
  // d K_s / d m_s = 1 / (dm_s/dK_s), d K_s / d K_phi = -(dm_s/dK_phi) / (dm_s/dK_s)
  const BendingLaw b = plastic_law(1e-5);
  const double Ks = 1.7, Kp = -0.4;
  const double ms = b.moment_s(Ks, Kp);
  Dual<2> out;
  ASSERT_TRUE(b.strain_s_for_moment(Dual<2>::variable(ms, 0), Dual<2>::variable(Kp, 1), out));
  const auto m = b.moment_s(Dual<2>::variable(Ks, 0), Dual<2>::variable(Kp, 1));
  EXPECT_NEAR(out.v, Ks, 1e-10);
  EXPECT_NEAR(out.d[0], 1.0 / m.d[0], 1e-8 / m.d[0]);
  EXPECT_NEAR(out.d[1], -m.d[1] / m.d[0], 1e-8 * std::abs(m.d[1] / m.d[0]));
}

TEST(Prestretch, TensionsAreTheStressFreeLawsAtTheTotalStretch) {
  for (auto kind : {model::LawKind::NeoHookean, model::LawKind::MooneyRivlin, model::LawKind::Skalak,
                    model::LawKind::Hookean}) {
    model::MembraneLaw base;
    base.kind = kind;
    base.b = 0.4;
    base.C = 2.0;
    model::MembraneLaw pre = base;
    pre.prestretch = 1.03;
    for (double l1 : {0.8, 1.0, 1.2})
      for (double l2 : {0.9, 1.0, 1.1}) {
        EXPECT_NEAR(pre.tension_s(l1, l2), base.tension_s(1.03 * l1, 1.03 * l2), 1e-14);
        EXPECT_NEAR(pre.tension_phi(l1, l2), base.tension_phi(1.03 * l1, 1.03 * l2), 1e-14);
        EXPECT_NEAR(pre.tension_s(l1, l2), pre.tension_s_from_energy(l1, l2), 1e-13);
        EXPECT_NEAR(pre.energy(l1, l2), base.energy(1.03 * l1, 1.03 * l2) / (1.03 * 1.03), 1e-15);
      }
  }
  model::MembraneLaw nh;
  nh.prestretch = 1.01;
  EXPECT_NEAR(nh.tension_s(1.0, 1.0), (1.0 - std::pow(1.01, -6.0)) / 3.0, 1e-15); // G (1 - lambda^-6)
}

TEST(Drainage, VolumeConditionAndItsEnergy) {
  model::FluidLaw f;
  f.kind = model::FluidKind::Liquid;
  f.PA = 0.3;
  f.P0 = 0.35;
  EXPECT_EQ(f.volume_condition(4.1, 0.2), 4.1 - model::FluidLaw::V0);
  EXPECT_EQ(f.compression_energy(4.1), 0.0);
  f.drainage = 0.02;
  const double V = 4.0, p0 = f.P0 - f.PA;
  // V = V0 - c (P_G - P0) holds at p = p0 + (V0 - V)/c
  EXPECT_NEAR(f.volume_condition(V, p0 + (model::FluidLaw::V0 - V) / f.drainage), 0.0, 1e-14);
  EXPECT_EQ(f.dvolume_condition_dp(), 0.02);
  // W_c' = -(P_G - P_A) along that law
  const double h = 1e-6;
  const double dW = (f.compression_energy(V + h) - f.compression_energy(V - h)) / (2 * h);
  EXPECT_NEAR(dW, -(p0 + (model::FluidLaw::V0 - V) / f.drainage), 1e-7);
}

TEST(EffectsModel, OffValuesLeaveTheModelAsItWas) {
  const model::Case c = testcases::repo_case("definity_fig7");
  model::Case off = c;
  off.effects.prestretch = 1.0;
  off.effects.drainage_compliance = 0.0;
  const model::Model a = model::make_model(c), b = model::make_model(off);
  EXPECT_FALSE(b.bending.plastic());
  EXPECT_EQ(b.unloaded_tension(), 0.0);
  EXPECT_EQ(a.fluid.P0, b.fluid.P0);
  EXPECT_EQ(b.fluid.P0, b.fluid.PA + 2.0 * b.gamma);
  EXPECT_EQ(b.fluid.drainage, 0.0);
}

TEST(EffectsModel, YieldAndPrestretchInDimensionlessForm) {
  model::Case c = testcases::reissner_shell(1e-5);
  c.effects.yield_stress = 30e6;
  model::Model m = model::make_model(c);
  const double h = *c.shell.thickness, chi = *c.shell.youngs_modulus * h;
  EXPECT_NEAR(m.bending.m_p, 30e6 * h * h / 4.0 / (chi * c.shell.radius), 1e-15);
  c.effects.yield_stress.reset();
  c.effects.yield_moment = 2e-7;
  EXPECT_NEAR(model::make_model(c).bending.m_p, 2e-7 / (chi * c.shell.radius), 1e-18);
  c.effects.yield_stress = 1e7; // both: refused
  EXPECT_THROW(model::make_model(c), std::invalid_argument);
  c.effects.yield_stress.reset();
  c.effects.prestretch = 1.02;
  m = model::make_model(c);
  EXPECT_NEAR(m.fluid.P0 - m.fluid.PA, 2.0 * m.unloaded_tension(), 1e-15); // Laplace, R = 1
  c.effects.drainage_compliance = 1e-20; // a gas: refused
  EXPECT_THROW(model::make_model(c), std::invalid_argument);
}

TEST(Prestretch, UnloadedShellObeysLaplace) {
  // The free shell, pre-stretched by 1 + e: it stays at the case's radius, held by the
  // overpressure P_over = 2 T / R with T its isotropic tension (Laplace, T = P_over R / 2).
  for (double e : {1e-3, 2e-2}) {
    auto c = testcases::soft_shell();
    c.effects.prestretch = 1.0 + e;
    const model::Model m = testcases::without_walls(c);
    shooting::ShootingSolver solver(m, {});
    Eigen::VectorXd u = solver.sphere_guess(testcases::at(2.5));
    u(1) = 1.01; // a perturbed pole stretch
    const auto s = solver.solve(testcases::at(2.5), u);
    ASSERT_TRUE(s.ok) << s.message;
    const auto o = solver.observe(u);
    const double T = m.law.tension_s(u(1), u(1));
    EXPECT_NEAR(u(1), 1.0, 1e-7);                     // the inflated radius is the case's
    EXPECT_NEAR(o.overpressure, 2.0 * T / u(1), 1e-6 * T); // T = P_over R / 2 (to the solve, as in test_sphere)
    EXPECT_NEAR(T, (1.0 - std::pow(1.0 + e, -6.0)) / 3.0, 1e-6 * T); // neo-Hookean at lambda = 1 + e
    EXPECT_NEAR(o.force, 0.0, 1e-12);
  }
}
