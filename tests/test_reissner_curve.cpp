// Reissner's linear regime, eqn (13a): F = 8 sqrt(chi kb) Delta / R0 is the point-load
// stiffness of a thin shell, the initial slope of F against the per-pole deformation Delta.
// Set-up: neo-Hookean (2-d Young's modulus = chi), isobaric gas, weak short-ranged repulsion
// (eqn 1 with W0^ = 1e-8 and deltaA = h/300, so that the film is thin next to Delta).
//
// A flat plate flattens a disc of radius ~ sqrt(2 R0 Delta), which is comparable to the bending
// length sqrt(R0 h) once Delta ~ h; the slope therefore falls below eqn (13) like sqrt(Delta/h)
// (observed: 0.96, 0.93, 0.89, 0.86 over Delta/h windows ending at 0.05, 0.1, 0.2, 0.4 for
// kb^ = 1e-6). The initial slope is the limit Delta -> 0: slopes r1, r2 are fitted over
// Delta in [0.025 h, 0.05 h] and [0.05 h, 0.1 h], and r0 = (sqrt(2) r1 - r2) / (sqrt(2) - 1)
// removes the sqrt(Delta/h) term. It must be within 5 % of eqn (13); the windowed slopes must
// lie below it, by the flattening correction (between 0.85 and 1).
#include <gtest/gtest.h>
#include <cstdio>
#include "model/asymptotes.hpp"
#include "problems/cases.hpp"
#include "problems/run_curve.hpp"

using namespace afm;

namespace {
struct Ratios { double window, extrapolated; };

Ratios reissner_ratio(double kb_hat) {
  const double h = model::asymptotes::thickness_from_kb_hat(kb_hat, 0.5); // h / R0 of reissner_shell
  model::Case c = testcases::reissner_shell(kb_hat, 1e-8, h / 300.0);
  c.run.max_deformation = 2.0 * 0.1 * h * c.shell.radius;   // Delta up to 0.1 h
  auto t = testcases::trace(c, 40);
  EXPECT_TRUE(t->curve.complete) << t->curve.reason;
  int n1 = 0, n2 = 0;
  const double k1 = testcases::slope_per_pole(t->curve, 0.025 * h, 0.05 * h, &n1);
  const double k2 = testcases::slope_per_pole(t->curve, 0.05 * h, 0.1 * h, &n2);
  EXPECT_GE(n1, 6);
  EXPECT_GE(n2, 6);
  const double k13 = model::asymptotes::reissner_13a(kb_hat, 1.0); // dF^/dDelta^ of eqn (13a)
  const double r1 = k1 / k13, r2 = k2 / k13;
  return {r1, (std::sqrt(2.0) * r1 - r2) / (std::sqrt(2.0) - 1.0)};
}
} // namespace

TEST(ReissnerCurve, ThinShellsTendToEqn13) {
  for (double kb : {1e-5, 1e-6}) {
    const Ratios r = reissner_ratio(kb);
    std::printf("kb^ = %g: slope / 8 sqrt(kb^) = %.4f over Delta in [0.025, 0.05] h, %.4f extrapolated to 0\n",
                kb, r.window, r.extrapolated);
    EXPECT_NEAR(r.extrapolated, 1.0, 0.05) << "kb^ = " << kb;
    EXPECT_GT(r.window, 0.85) << "kb^ = " << kb;
    EXPECT_LT(r.window, 1.0) << "kb^ = " << kb;
  }
}
