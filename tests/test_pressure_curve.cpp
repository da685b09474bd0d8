// Pressure-dominated regime, eqn (17b): F = 8 sqrt(chi kb) Delta/R0 + 4 pi chi R0 (Delta/R0)^3
// for a constant-volume (liquid-filled) shell at kb^ = 1e-5: within 10 % for Delta/R0 <= 0.05;
// the departure up to Delta/R0 = 0.2 is printed (docs/validation-tables.md).
#include <gtest/gtest.h>
#include <cstdio>
#include "model/asymptotes.hpp"
#include "problems/cases.hpp"
#include "problems/run_curve.hpp"

using namespace afm;

TEST(PressureCurve, ConstantVolumeFollowsEqn17) {
  model::Case c = testcases::reissner_shell(1e-5, 1e-5, 2e-3);
  c.fluid.kind = model::FluidKind::Liquid;
  c.run.max_deformation = 0.4 * c.shell.radius; // Delta = 0.2 R0 per pole
  auto t = testcases::trace(c, 40, 1e-8, 0, "odeint"); // odeint: 5x faster, same curve (ConsistencyCurve)
  const auto& curve = t->curve;
  std::printf("curve: %s, %zu points, last Delta/R0 = %.3f\n", curve.reason.c_str(), curve.points.size(),
              curve.points.empty() ? 0.0 : 0.5 * curve.points.back().delta_c);
  const double kb = t->model.bending.kb;
  for (double d : {0.01, 0.02, 0.03, 0.05, 0.075, 0.1, 0.15, 0.2}) {
    const double F = d < 0.2 ? testcases::force_at(curve, 2.0 * d) : curve.points.back().obs.force;
    if (std::isnan(F)) continue;
    const double F17 = model::asymptotes::reissner_cubic_17b(kb, d);
    std::printf("Delta/R0 = %5.3f: F^ = %.4e, eqn (17b) %.4e, ratio %.3f\n", d, F, F17, F / F17);
    if (d <= 0.05) EXPECT_NEAR(F / F17, 1.0, 0.10) << "Delta/R0 = " << d;
  }
  ASSERT_TRUE(curve.complete) << curve.reason;
}
