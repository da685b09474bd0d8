// Buckling of the PAH/PSS capsule (Fig. 4): the contact turns from a disc into a ring around a
// dimple with Delta/h between 1.8 and 3 (eqn 15 says ~2.5; measured 50-60 nm per pole), the
// slope of F drops there, and the earlier change of sign of the pole curvature is reported
// separately, not as the buckling point.
#include <gtest/gtest.h>
#include <cstdio>
#include "io/case_file.hpp"
#include "problems/run_curve.hpp"

using namespace afm;

TEST(BucklingCurve, PAHPSSBucklesNearEqn15) {
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/pahpss_fig4.toml");
  c.run.max_deformation = 200e-9;
  auto t = testcases::trace(c, 60);
  const auto& curve = t->curve;
  ASSERT_TRUE(curve.complete) << curve.reason;
  ASSERT_TRUE(curve.buckling.found);
  const double L = t->model.scales.length, h = *c.shell.thickness;
  const double per_pole = 0.5 * curve.buckling.delta_c * L;
  std::printf("PAH/PSS buckling: Delta = %.1f nm per pole, Delta/h = %.2f, F = %.3g nN\n", per_pole * 1e9,
              per_pole / h, curve.buckling.force * t->model.scales.force() * 1e9);
  EXPECT_GT(per_pole / h, 1.8);
  EXPECT_LT(per_pole / h, 3.0);
  // the slope of F against Delta_C drops across the buckling point
  const size_t b = curve.buckling.index;
  ASSERT_GT(b, 6u);
  ASSERT_LT(b + 6, curve.points.size());
  auto slope = [&](size_t i, size_t j) {
    return (curve.points[j].obs.force - curve.points[i].obs.force) / (curve.points[j].delta_c - curve.points[i].delta_c);
  };
  EXPECT_LT(slope(b, b + 6), 0.7 * slope(b - 6, b - 1));
  // the pole curvature changes sign inside the film long before
  ASSERT_TRUE(curve.curvature_sign_change.found);
  EXPECT_LT(curve.curvature_sign_change.delta_c, 0.5 * curve.buckling.delta_c);

  // ended at the buckling event (a regime map's sweeps, --stop-at buckling): the same path up to
  // the confirming point, so the same buckling point, and nothing after it
  shooting::ShootingSettings s;
  s.max_pole_deformation = 0.5 * c.run.max_deformation / c.shell.radius;
  shooting::ShootingSolver solver(t->model, s);
  path::PathSettings ps;
  ps.max_deformation = c.run.max_deformation / c.shell.radius;
  ps.points = 60;
  ps.stop_at_buckling = true;
  const path::ForceCurve stopped = path::trace_curve(solver, t->model, ps);
  ASSERT_TRUE(stopped.complete) << stopped.reason;
  ASSERT_TRUE(stopped.buckling.found);
  EXPECT_NEAR(stopped.buckling.delta_c, curve.buckling.delta_c, 1e-9 * curve.buckling.delta_c);
  EXPECT_NEAR(stopped.buckling.force, curve.buckling.force, 1e-9 * curve.buckling.force);
  EXPECT_EQ(stopped.buckling.index, curve.buckling.index);
  EXPECT_LT(stopped.points.size(), curve.points.size());
  EXPECT_TRUE(stopped.points.back().obs.ring_contact); // the confirming point is the last
}
