// The pole-to-pole solve (issue 3): with identical flat walls it must reproduce the
// equatorially symmetric half-shell solve, stay symmetric, and push the substrate as hard as
// the cantilever. (Different wetting does not reach contact yet: see the issue-3 note.)
#include <gtest/gtest.h>
#include <cstdio>
#include "io/case_file.hpp"
#include "problems/cases.hpp"
#include "problems/run_curve.hpp"

using namespace afm;

namespace {
std::unique_ptr<testcases::Traced> trace_mode(const model::Case& c, bool full, int points) {
  shooting::ShootingSettings s;
  s.integrator = "odeint";
  s.force_pole_to_pole = full;
  return testcases::trace(c, points, s);
}
using testcases::definity;
} // namespace

TEST(PoleToPoleCurve, SymmetricLimitOfTheFullSolve) {
  const model::Case c = definity(200e-9);
  auto half = trace_mode(c, false, 20);
  auto full = trace_mode(c, true, 20);
  ASSERT_TRUE(half->curve.complete && full->curve.complete) << full->curve.reason;
  EXPECT_TRUE(full->solver->pole_to_pole());
  EXPECT_NEAR(full->curve.z_cs_zero, half->curve.z_cs_zero, 1e-9);
  const auto& a = half->curve.points.back().obs;
  const auto& b = full->curve.points.back().obs;
  EXPECT_NEAR(b.force / a.force, 1.0, 1e-8);
  EXPECT_NEAR(b.volume, a.volume, 1e-9);
  EXPECT_NEAR(b.W_stretch / a.W_stretch, 1.0, 1e-7);
  // the full solve stays symmetric about the equator
  EXPECT_NEAR(b.south_pole_height, b.z_cs - b.z_pole, 1e-9);
  EXPECT_NEAR(b.south_pole_curvature, b.pole_curvature, 1e-7);
  EXPECT_NEAR(b.force_equator / b.force, 1.0, 1e-7); // cantilever push = substrate push
}
