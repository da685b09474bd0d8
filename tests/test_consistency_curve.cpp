// Checks along a whole curve that tie the numbers together (FORMULATION.md section 8):
//  - the two force computations (eqn 6 traction integral, equator balance) agree to 1e-4;
//  - energy consistency F = -dU_T/dz_cs (finite differences between neighbouring points);
//  - refining the integration tolerance and the segments converges.
#include <gtest/gtest.h>
#include <cstdio>
#include "io/case_file.hpp"
#include "problems/cases.hpp"
#include "problems/run_curve.hpp"

using namespace afm;

namespace {
using testcases::definity;
double max_force(const path::ForceCurve& c) {
  double f = 0;
  for (const auto& p : c.points) f = std::max(f, std::abs(p.obs.force));
  return f;
}
} // namespace

TEST(ConsistencyCurve, TwoForcesAndEnergyAgree) {
  for (const char* stem : {"definity_fig7", "pahpss_fig4"}) {
    SCOPED_TRACE(stem);
    model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
    c.run.max_deformation = std::min(c.run.max_deformation, 200e-9);
    auto t = testcases::trace(c, 80);
    ASSERT_TRUE(t->curve.complete) << t->curve.reason;
    const auto& pts = t->curve.points;
    const double fmax = max_force(t->curve);
    double worst_two = 0, worst_energy = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      worst_two = std::max(worst_two, std::abs(pts[i].obs.force_equator - pts[i].obs.force) / fmax);
      if (i == 0) continue;
      const double dU = pts[i].obs.total_energy() - pts[i - 1].obs.total_energy();
      const double dz = pts[i].obs.z_cs - pts[i - 1].obs.z_cs;
      if (std::abs(dz) < 1e-9) continue;
      const double F_mid = 0.5 * (pts[i].obs.force + pts[i - 1].obs.force);
      worst_energy = std::max(worst_energy, std::abs(-dU / dz - F_mid) / fmax);
    }
    std::printf("%s: max |F_eq - F| / F_max = %.2e, max |-dU/dz_cs - F| / F_max = %.2e (%zu points)\n", stem,
                worst_two, worst_energy, pts.size());
    EXPECT_LT(worst_two, 1e-4);
    EXPECT_LT(worst_energy, 2e-3);
  }
}

TEST(ConsistencyCurve, ToleranceAndSegmentRefinementConverge) {
  // F at exactly Delta_C = 200 nm (the last point is solved there), against the finest run:
  // odeint at rtol 1e-12. The error must fall with the tolerance; CVODES must agree with it
  // (its BDF quadrature of the traction carries ~5e-7 relative noise: docs/validation.md).
  const model::Case c = definity(200e-9);
  auto ref = testcases::trace(c, 20, 1e-12, 0, "odeint");
  ASSERT_TRUE(ref->curve.complete);
  const double F_ref = ref->curve.points.back().obs.force;
  for (double rtol : {1e-7, 1e-8, 1e-9, 1e-10}) {
    auto t = testcases::trace(c, 20, rtol, 0, "odeint");
    ASSERT_TRUE(t->curve.complete) << t->curve.reason;
    const double err = std::abs(t->curve.points.back().obs.force / F_ref - 1.0);
    std::printf("odeint rtol %.0e: |F / F_ref - 1| at Delta_C = 200 nm: %.2e\n", rtol, err);
    EXPECT_LT(err, 100.0 * rtol);
  }
  for (double rtol : {1e-8, 1e-10}) {
    auto t = testcases::trace(c, 20, rtol, 0, "cvodes");
    ASSERT_TRUE(t->curve.complete) << t->curve.reason;
    const double err = std::abs(t->curve.points.back().obs.force / F_ref - 1.0);
    std::printf("cvodes rtol %.0e: |F / F_ref - 1| at Delta_C = 200 nm: %.2e\n", rtol, err);
    EXPECT_LT(err, 1e-5);
  }
  // twice and three times the automatic segment count give the same force
  const int n_auto = static_cast<int>(ref->solver->nodes().size()) - 1;
  for (int factor : {2, 3}) {
    auto t = testcases::trace(c, 20, 1e-12, factor * n_auto, "odeint");
    ASSERT_TRUE(t->curve.complete);
    const double err = std::abs(t->curve.points.back().obs.force / F_ref - 1.0);
    std::printf("%d segments: |F / F_ref - 1| = %.2e\n", factor * n_auto, err);
    EXPECT_LT(err, 1e-9);
  }
}

TEST(ConsistencyCurve, CvodesAndOdeintGiveTheSameCurve) {
  const model::Case c = definity(400e-9);
  auto a = testcases::trace(c, 30, 1e-9, 0, "cvodes");
  auto b = testcases::trace(c, 30, 1e-9, 0, "odeint");
  ASSERT_TRUE(a->curve.complete && b->curve.complete);
  const double fmax = max_force(a->curve);
  double worst = 0;
  for (double d : {0.01, 0.05, 0.1, 0.15}) // Delta_C^ (interpolated along each curve)
    worst = std::max(worst, std::abs(testcases::force_at(a->curve, d) - testcases::force_at(b->curve, d)) / fmax);
  worst = std::max(worst, std::abs(a->curve.points.back().obs.force - b->curve.points.back().obs.force) / fmax);
  std::printf("cvodes vs odeint: max |dF| / F_max = %.2e\n", worst);
  EXPECT_LT(worst, 1e-5);
  // 5e-7 R0 (1 pm here): the CVODES traction quadrature noise (~1e-8 chi R0) over the film's
  // small slope dF/dz_cs at F = 0 (docs/validation.md).
  EXPECT_NEAR(a->curve.z_cs_zero, b->curve.z_cs_zero, 5e-7);
}
