// The paper's published estimates (section III) come back from curves simulated with the
// paper's parameters, each within the accuracy its route has (docs/estimate.md, "Accuracy"):
// E ~ 252 MPa for PAH/PSS from the slope (h as the paper took it) and from slope plus
// buckling point; chi = 0.19 N/m, kb = 5.8e-16 N m for Definity; chi = 7.7e-3 N/m,
// kb = 1.76e-15 N m for Abou-Saleh's bubble; and the capsule and isobaric-buckling routes on
// the teaching cases. Odeint integrator, one curve per case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis/estimate.hpp"
#include "problems/cases.hpp"
#include "sim/simulate.hpp"

namespace {

using afm::analysis::DeformationData;
using afm::analysis::estimate;

struct Simulated {
  afm::model::Case c;
  DeformationData data;
  std::optional<double> buckling_delta_c;
};

/// The case's contact branch up to where Delta_C stops rising, as DATA.
Simulated simulated(const std::string& stem, int points) {
  Simulated s{afm::testcases::repo_case(stem), {}, {}};
  s.c.run.integrator = "odeint";
  s.c.run.points = points;
  const auto curve = afm::sim::simulate(s.c);
  EXPECT_TRUE(curve.complete) << stem << ": " << curve.reason;
  const double end = curve.monotone_end_m();
  for (std::size_t i = 0; i < curve.delta_c_m.size() && curve.delta_c_m[i] <= end; ++i) {
    s.data.delta_c.push_back(curve.delta_c_m[i]);
    s.data.force.push_back(curve.force_N[i]);
  }
  s.buckling_delta_c = curve.buckling_delta_c_m;
  return s;
}

/// estimate / truth, printed for docs/estimate.md's accuracy table.
double ratio(const afm::analysis::EstimateResult& r, const char* key, double truth) {
  const double q = r.properties.at(key).value / truth;
  std::printf("  %s %s: %.4g (%.3f of %.4g)\n", r.route.c_str(), key, r.properties.at(key).value, q, truth);
  return q;
}

TEST(EstimatePaper, PahPssYoungsModulusFromSlopeAndBucklingPoint) {
  const auto s = simulated("pahpss_fig4", 100);
  // The paper's procedure: h = 25 nm (Elsner et al.; eqn 15 agrees), E from the Reissner slope.
  const auto slope = estimate(s.data, s.c, "reissner");
  ASSERT_TRUE(slope.ok()) << slope.reason;
  EXPECT_NEAR(ratio(slope, "youngs_modulus", 252e6), 1.0, 0.10); // measured 0.97
  // Both from the curve: the simulated shell buckles at Delta / h ~ 2.0, not eqn (15)'s 2.5,
  // so h comes out low and E ~ 1 / h^2 high.
  const auto both = estimate(s.data, s.c);
  ASSERT_TRUE(both.ok()) << both.reason;
  EXPECT_EQ(both.route, "reissner+buckling");
  EXPECT_NEAR(ratio(both, "thickness", 25e-9), 1.0, 0.25);      // measured 0.81
  EXPECT_NEAR(ratio(both, "youngs_modulus", 252e6), 1.0, 0.60); // measured 1.48
  // The route's buckling point is the simulator's (sim metadata), to the route's resolution.
  ASSERT_TRUE(s.buckling_delta_c);
  const auto& b = both.fits.at(1).parameters.at("delta_c_m");
  EXPECT_NEAR(b.value, *s.buckling_delta_c, 2 * std::sqrt(12.0) * *b.stderr_ + 1e-12);
}

TEST(EstimatePaper, DefinityAreaDilatationAndBendingModuli) {
  const auto s = simulated("definity_fig7", 80);
  const auto r = estimate(s.data, s.c);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.route, "reissner+cubic");
  EXPECT_NEAR(ratio(r, "area_dilatation_modulus", 0.19), 1.0, 0.45); // measured 0.62
  EXPECT_NEAR(ratio(r, "bending_modulus", 5.8e-16), 1.0, 0.40);      // measured 1.05
}

TEST(EstimatePaper, AbouSalehAreaDilatationAndBendingModuli) {
  const auto s = simulated("lipid_abousaleh_fig9", 80);
  const auto r = estimate(s.data, s.c);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(ratio(r, "area_dilatation_modulus", 7.7e-3), 1.0, 0.45); // measured 0.81
  EXPECT_NEAR(ratio(r, "bending_modulus", 1.76e-15), 1.0, 0.40);       // measured 0.67
}

TEST(EstimatePaper, CapsuleCubicRule) {
  const auto s = simulated("teaching_cubic", 80);
  const auto r = estimate(s.data, s.c);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.route, "cubic");
  EXPECT_NEAR(ratio(r, "youngs_modulus", *s.c.shell.youngs_modulus), 1.0, 0.10); // measured 1.06
}

TEST(EstimatePaper, IsobaricShellBucklesWhereEqn15Says) {
  const auto s = simulated("teaching_pogorelov", 100);
  const auto r = estimate(s.data, s.c, "reissner+buckling");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(ratio(r, "thickness", *s.c.shell.thickness), 1.0, 0.05);           // measured 1.00
  EXPECT_NEAR(ratio(r, "youngs_modulus", *s.c.shell.youngs_modulus), 1.0, 0.10); // measured 1.00
}

} // namespace
