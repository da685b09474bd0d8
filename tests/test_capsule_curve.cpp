// The PLA capsule of Fig. 10 (R0 = 2 um): a liquid-filled shell (V = V0, P_G a Lagrange
// multiplier) pressed by a spherical tip onto a flat substrate, both adhesive (eqn 1). Its
// walls differ, so the contact branch is reached by the wall homotopy (path/wall_homotopy.hpp)
// from the symmetric arrangement. Checked:
//  - the volume is conserved along the whole curve (the constraint of eqn 8b);
//  - the force at Delta/R0 = 0.2 per pole against the cubic law (16b), F = 4 pi chi R0 (Delta/R0)^3;
//    the paper draws the PLA curves as "a pronounced cubic"; measured with afmshell curve:
//    F / F_16b = 0.87 for R0 = 5 um and 0.94 for R0 = 2 um, and the force grows faster than
//    linearly (local exponent ~2 at the end, not yet 3: eqn 16b is the large-deformation limit);
//  - the slight top/bottom asymmetry a spherical tip gives: the tip's contact is narrower than
//    the substrate's and the widest circle of the shell sits above mid-height;
//  - a paraboloidal tip of the same apex radius (cases/pla_fig10_R2_paraboloid.toml) gives the
//    same curve to the small difference of the two shapes;
//  - the blended models at the homotopy's ends: t = 0 is the symmetric arrangement, t = 1 the case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "io/case_file.hpp"
#include "model/asymptotes.hpp"
#include "path/wall_homotopy.hpp"
#include "problems/cases.hpp"
#include "problems/run_curve.hpp"

namespace afm {
namespace {

using CapsuleCurve = testcases::Traced;

std::unique_ptr<CapsuleCurve> trace_capsule(int points, const std::string& stem = "pla_fig10_R2") {
  shooting::ShootingSettings s;
  s.integrator = "odeint";
  return testcases::trace(testcases::repo_case(stem), points, s);
}

const CapsuleCurve& capsule() {
  static const std::unique_ptr<CapsuleCurve> t = trace_capsule(12);
  return *t;
}

TEST(CapsuleCurve, ReachesTheEndWithTheVolumeConserved) {
  const auto& t = capsule();
  ASSERT_TRUE(t.curve.complete) << t.curve.reason;
  ASSERT_GE(t.curve.points.size(), 8u);
  double worst = 0.0;
  for (const auto& p : t.curve.points) worst = std::max(worst, std::abs(p.obs.volume / model::FluidLaw::V0 - 1.0));
  std::printf("largest |V/V0 - 1| along the curve: %.3g\n", worst);
  EXPECT_LT(worst, 1e-7);
  // the two force computations agree (cantilever traction and substrate traction, eqn 6)
  const double fmax = t.curve.points.back().obs.force;
  for (const auto& p : t.curve.points) EXPECT_NEAR(p.obs.force, p.obs.force_equator, 1e-4 * fmax);
}

TEST(CapsuleCurve, ForceAtTwentyPercentFollowsTheCubicLaw) {
  const auto& t = capsule();
  ASSERT_TRUE(t.curve.complete) << t.curve.reason;
  const auto& end = t.curve.points.back();
  const double delta = 0.5 * end.delta_c; // per pole, as in eqn (16b)
  const double f16b = model::asymptotes::cubic_16b(delta); // dimensionless: F / (chi R0)
  const double ratio = end.obs.force / f16b;
  // local exponent d ln F / d ln Delta over the last quarter of the curve
  const auto& q = t.curve.points[t.curve.points.size() * 3 / 4];
  const double exponent = std::log(end.obs.force / q.obs.force) / std::log(end.delta_c / q.delta_c);
  std::printf("Delta/R0 = %.3f per pole: F^ = %.4g, eqn (16b) %.4g, ratio %.3f; local exponent %.2f\n", delta,
              end.obs.force, f16b, ratio, exponent);
  EXPECT_NEAR(delta, 0.2, 1e-9); // the case ends at Delta_C / D0 = 0.2, i.e. Delta / R0 = 0.2 per pole
  EXPECT_GT(ratio, 0.75);
  EXPECT_LT(ratio, 1.25);
  EXPECT_GT(exponent, 1.5);
}

TEST(CapsuleCurve, SphericalTipGivesASlightTopBottomAsymmetry) {
  auto& t = const_cast<CapsuleCurve&>(capsule());
  ASSERT_TRUE(t.curve.complete) << t.curve.reason;
  const path::Profile pr = t.solver->profile(t.curve.points.back().u);
  const auto widest = std::max_element(pr.r.begin(), pr.r.end()) - pr.r.begin();
  const double z_n = pr.z.front(), z_s = pr.z.back();
  const double rel = (pr.z[static_cast<size_t>(widest)] - z_s) / (z_n - z_s);
  auto contact = [&](const std::vector<double>& pi) {
    double mx = 0.0, rc = 0.0;
    for (double v : pi) mx = std::max(mx, std::abs(v));
    for (size_t i = 0; i < pi.size(); ++i)
      if (std::abs(pi[i]) > 1e-2 * mx) rc = std::max(rc, pr.r[i]);
    return rc;
  };
  const double a_tip = contact(pr.Pi_cantilever), a_sub = contact(pr.Pi_substrate);
  std::printf("widest circle at %.4f of the height; contact radius tip %.4f, substrate %.4f R0\n", rel, a_tip, a_sub);
  EXPECT_GT(rel, 0.5 + 1e-3);
  EXPECT_LT(rel, 0.6);
  EXPECT_LT(a_tip, a_sub);
  EXPECT_GT(a_tip, 0.8 * a_sub); // slight
}

// A general tip through the same path: the paraboloid with the sphere's apex radius lies below
// it by sigma^4 / (8 Rc^3) ~ 5e-5 R0 at the contact's edge, a few per cent of the film; measured:
// the end forces differ by 6.7e-5 relative.
TEST(CapsuleCurve, ParaboloidTipGivesTheSphereCurve) {
  const auto& sphere = capsule();
  const auto para = trace_capsule(12, "pla_fig10_R2_paraboloid");
  ASSERT_TRUE(sphere.curve.complete) << sphere.curve.reason;
  ASSERT_TRUE(para->curve.complete) << para->curve.reason;
  const double fs = sphere.curve.points.back().obs.force, fp = para->curve.points.back().obs.force;
  std::printf("end force: sphere %.8g, paraboloid %.8g (relative %.3g)\n", fs, fp, fp / fs - 1.0);
  EXPECT_NEAR(fp / fs, 1.0, 1e-3);
  EXPECT_NE(fp, fs); // two shapes, two computations
}

TEST(WallHomotopy, BlendEndsAreTheSymmetricWallsAndTheCase) {
  const model::Case c = testcases::repo_case("pla_fig10_R2");
  const model::Model m = model::make_model(c);
  ASSERT_TRUE(path::needs_wall_homotopy(m));
  const model::Model m0 = path::blend_cantilever(m, 0.0);
  EXPECT_TRUE(m0.symmetric());
  const model::Model mh = path::blend_cantilever(m, 0.5);
  EXPECT_DOUBLE_EQ(mh.cantilever.Rc, 2.0 * m.cantilever.Rc);
  const model::Model m1 = path::blend_cantilever(m, 1.0);
  EXPECT_EQ(m1.cantilever.Rc, m.cantilever.Rc);
  EXPECT_FALSE(m1.symmetric());
  EXPECT_THROW(path::blend_cantilever(m, 1.5), std::invalid_argument);
}

} // namespace
} // namespace afm
