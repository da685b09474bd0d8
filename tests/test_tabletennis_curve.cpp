// The table-tennis ball in air (Fig. 6): repulsive Hamaker potential (eqn 2), isobaric gas.
// The linear branch follows Reissner (eqn 13) and the shell buckles near Delta/h ~ 2.43.
#include <gtest/gtest.h>
#include <cstdio>
#include "io/case_file.hpp"
#include "model/asymptotes.hpp"
#include "problems/run_curve.hpp"

using namespace afm;

TEST(TableTennisCurve, BucklesNearDeltaOverH243) {
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/tabletennis_fig6.toml");
  c.run.max_deformation = 2.0 * 3.0 * *c.shell.thickness; // Delta/h up to 3
  auto t = testcases::trace(c, 80, 1e-8, 0, "odeint");
  ASSERT_TRUE(t->curve.complete) << t->curve.reason;
  ASSERT_TRUE(t->curve.buckling.found);
  const double h = *c.shell.thickness / c.shell.radius;
  const double d_over_h = 0.5 * t->curve.buckling.delta_c / h;
  std::printf("table tennis: buckling at Delta/h = %.3f (paper 2.43); first ring contact at %.3f\n", d_over_h,
              0.5 * t->curve.ring_contact.delta_c / h);
  EXPECT_NEAR(d_over_h, 2.43, 0.25);
  // Reissner on the early branch: R0 F / (E h^3) = 4 / sqrt(3 (1 - nu^2)) Delta/h, eqn (13a)
  const double k = testcases::slope_per_pole(t->curve, 0.2 * h, 0.6 * h);
  const double reissner = model::asymptotes::reissner_13a(t->model.bending.kb, 1.0); // dF^/dDelta^
  std::printf("table tennis: initial slope / eqn (13) = %.3f\n", k / reissner);
  EXPECT_NEAR(k / reissner, 1.0, 0.1);
}
