// The paper's estimators (analysis/estimate.hpp) on curves made of the analytic laws themselves
// (model/asymptotes.hpp), noise-free and with seeded noise: each route gives back the
// parameters the curve was made with, to the accuracy of its fit; bad inputs get their own
// error.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "analysis/estimate.hpp"
#include "analysis/estimate_fits.hpp"
#include "analysis/estimate_ranges.hpp"
#include "model/asymptotes.hpp"
#include "model/model.hpp"
#include "problems/cases.hpp"

namespace {

namespace as = afm::model::asymptotes;
using afm::analysis::DeformationData;
using afm::analysis::estimate;
using afm::analysis::EstimateResult;

/// A polymer shell with a gas core: R0 = 5 um, h from kb^ = 1e-5, E = 100 MPa, nu = 0.5.
afm::model::Case polymer() { return afm::testcases::reissner_shell(1e-5); }
/// A lipid shell with a gas core at 1 atm: chi = 0.2 N/m, kb = 5e-16 N m, R0 = 2 um.
afm::model::Case lipid() { return afm::testcases::soft_shell(); }
/// A liquid-filled capsule in the polymer form: R0 = 5 um, h = 25 nm, E = 1 MPa.
afm::model::Case capsule() {
  afm::model::Case c = polymer();
  c.shell.youngs_modulus = 1e6;
  c.shell.thickness = 25e-9;
  c.fluid.kind = afm::model::FluidKind::Liquid;
  return c;
}

/// n points of F(Delta_C) on (0, max], plus Gaussian noise of rms `noise` (seed fixed).
DeformationData curve_of(const std::function<double(double)>& F, double max, int n, double noise = 0,
                         unsigned seed = 11) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  DeformationData d;
  d.kind = "deformation-csv";
  for (int i = 1; i <= n; ++i) {
    const double x = max * i / n;
    d.delta_c.push_back(x);
    d.force.push_back(F(x) + noise * g(rng));
  }
  if (noise > 0) d.noise = noise;
  return d;
}

struct Shell {
  double R0, chi, kb, kb_hat, h_hat, Y, P0_hat;
};
Shell shell_of(const afm::model::Case& c) {
  const auto m = afm::model::make_model(c);
  const double R0 = c.shell.radius, chi = m.scales.tension;
  return {R0, chi, m.bending.kb * chi * R0 * R0, m.bending.kb, as::thickness(m), m.law.small_strain_youngs(), m.fluid.P0};
}

/// Eqn (13b) in SI.
std::function<double(double)> reissner_law(const Shell& s) {
  return [s](double dc) { return s.chi * s.R0 * as::reissner_13b(s.kb_hat, dc / s.R0, s.Y); };
}
/// Eqn (13b) up to the buckling point of eqn (15), eqn (14) after it.
std::function<double(double)> buckling_law(const Shell& s) {
  const double db = s.R0 * as::buckling_delta_c_15(s.h_hat);
  return [s, db](double dc) {
    return dc <= db ? s.chi * s.R0 * as::reissner_13b(s.kb_hat, dc / s.R0, s.Y)
                    : s.chi * s.R0 * as::pogorelov_14(s.kb_hat, s.h_hat, 0.5 * dc / s.R0);
  };
}
/// Eqn (17a) (gas) in SI.
std::function<double(double)> law_17a(const Shell& s) {
  return [s](double dc) { return s.chi * s.R0 * as::reissner_cubic_17a(s.kb_hat, s.P0_hat, 0.5 * dc / s.R0, s.Y); };
}

double rel(double a, double b) { return std::abs(a / b - 1.0); }

TEST(Estimate, ReissnerGivesYoungsModulusWithThicknessKnown) {
  const auto c = polymer();
  const Shell s = shell_of(c);
  const auto r = estimate(curve_of(reissner_law(s), 100e-9, 60), c, "reissner");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT(rel(r.properties.at("youngs_modulus").value, *c.shell.youngs_modulus), 1e-9);
  EXPECT_EQ(r.properties.count("thickness"), 0u);
  ASSERT_EQ(r.fits.size(), 1u);
  EXPECT_EQ(r.fits[0].law, "13b");
  EXPECT_EQ(r.fits[0].points, 60); // a straight line is linear all the way
  EXPECT_GT(*r.r2, 0.999999);
}

TEST(Estimate, ReissnerWithNoiseIsWithinItsStandardError) {
  const auto c = polymer();
  const Shell s = shell_of(c);
  const double fmax = reissner_law(s)(100e-9);
  const auto r = estimate(curve_of(reissner_law(s), 100e-9, 200, 0.02 * fmax), c, "reissner");
  ASSERT_TRUE(r.ok()) << r.reason;
  const auto& E = r.properties.at("youngs_modulus");
  ASSERT_TRUE(E.stderr_);
  EXPECT_LT(*E.stderr_ / E.value, 0.02);
  EXPECT_LT(std::abs(E.value - *c.shell.youngs_modulus), 4 * *E.stderr_);
}

TEST(Estimate, ReissnerOnALipidShellGivesKbWithChiKnown) {
  const auto c = lipid();
  const Shell s = shell_of(c);
  const auto r = estimate(curve_of(reissner_law(s), 50e-9, 40), c, "reissner");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT(rel(r.properties.at("bending_modulus").value, *c.shell.bending_modulus), 1e-9);
}

TEST(Estimate, ReissnerWindowStartsAfterTheContactFoot) {
  // F = k (D - d0 + d0 exp(-D / d0)): zero force and slope at contact, the line k (D - d0) beyond.
  const auto c = polymer();
  const Shell s = shell_of(c);
  const double k = reissner_law(s)(1.0), d0 = 5e-9;
  const auto foot = [&](double x) { return k * (x - d0 + d0 * std::exp(-x / d0)); };
  const auto r = estimate(curve_of(foot, 200e-9, 100), c, "reissner");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_GT(r.fits[0].range_m[0], 2 * d0);
  EXPECT_LT(rel(r.properties.at("youngs_modulus").value, *c.shell.youngs_modulus), 0.002);
}

TEST(Estimate, BucklingPointGivesThicknessAndModulus) {
  const auto c = polymer();
  const Shell s = shell_of(c);
  const double db = s.R0 * as::buckling_delta_c_15(s.h_hat);
  const auto r = estimate(curve_of(buckling_law(s), 3 * db, 300), c, "reissner+buckling");
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_EQ(r.fits.size(), 2u);
  EXPECT_EQ(r.fits[1].law, "15");
  const double spacing = 3 * db / 300;
  EXPECT_LE(std::abs(r.fits[1].range_m[0] - db), spacing * 1.001); // the last point before the drop
  const auto& h = r.properties.at("thickness");
  const auto& E = r.properties.at("youngs_modulus");
  // h from the last point before the drop: low by up to one spacing; E ~ 1 / h^2.
  EXPECT_LT(rel(h.value, *c.shell.thickness), 1.001 * spacing / db);
  EXPECT_LT(rel(E.value, *c.shell.youngs_modulus), 2.05 * spacing / db);
  ASSERT_TRUE(h.stderr_ && E.stderr_);
  EXPECT_NEAR(*h.stderr_, spacing / 5 / std::sqrt(12.0), 0.2 * spacing / 5);
  EXPECT_LT(std::abs(E.value - *c.shell.youngs_modulus), 4 * *E.stderr_);
  EXPECT_EQ(afm::analysis::default_route(curve_of(buckling_law(s), 3 * db, 300), c), "reissner+buckling");
}

TEST(Estimate, PogorelovSlopeGivesThicknessAndModulus) {
  const auto c = polymer();
  const Shell s = shell_of(c);
  const double db = s.R0 * as::buckling_delta_c_15(s.h_hat);
  const auto r = estimate(curve_of(buckling_law(s), 3 * db, 300), c, "reissner+pogorelov");
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_EQ(r.fits.size(), 3u);
  EXPECT_EQ(r.fits[2].law, "14");
  EXPECT_GT(*r.fits[2].r2, 0.999999);
  EXPECT_LT(rel(r.properties.at("thickness").value, *c.shell.thickness), 1e-6);
  EXPECT_LT(rel(r.properties.at("youngs_modulus").value, *c.shell.youngs_modulus), 1e-6);
  EXPECT_NEAR(r.groups.at("buckling_delta_over_h").get<double>(), 2.5, 0.5 * 3 * db / 300 / *c.shell.thickness + 1e-9);
}

TEST(Estimate, BucklingWithNoiseStillFindsTheDrop) {
  const auto c = polymer();
  const Shell s = shell_of(c);
  const double db = s.R0 * as::buckling_delta_c_15(s.h_hat);
  const double fb = buckling_law(s)(db);
  const auto d = curve_of(buckling_law(s), 3 * db, 600, 0.01 * fb);
  const auto r = estimate(d, c, "reissner+buckling");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT(rel(r.properties.at("thickness").value, *c.shell.thickness), 0.03);
  EXPECT_LT(rel(r.properties.at("youngs_modulus").value, *c.shell.youngs_modulus), 0.06);
}

TEST(Estimate, ReissnerCubicGivesChiAndKbTogether) {
  const auto c = lipid();
  const Shell s = shell_of(c);
  const auto r = estimate(curve_of(law_17a(s), 0.4 * s.R0, 80), c, "reissner+cubic");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.fits[0].law, "17a");
  EXPECT_LT(rel(r.properties.at("area_dilatation_modulus").value, *c.shell.area_dilatation_modulus), 1e-6);
  EXPECT_LT(rel(r.properties.at("bending_modulus").value, *c.shell.bending_modulus), 1e-6);
  EXPECT_NEAR(r.groups.at("kb_hat").get<double>(), s.kb_hat, 1e-6 * s.kb_hat);
  EXPECT_EQ(afm::analysis::default_route(curve_of(law_17a(s), 0.4 * s.R0, 80), c), "reissner+cubic");
}

TEST(Estimate, ReissnerCubicWithNoiseIsWithinItsStandardErrors) {
  const auto c = lipid();
  const Shell s = shell_of(c);
  const double fmax = law_17a(s)(0.4 * s.R0);
  const auto r = estimate(curve_of(law_17a(s), 0.4 * s.R0, 200, 0.01 * fmax), c, "reissner+cubic");
  ASSERT_TRUE(r.ok()) << r.reason;
  for (const char* k : {"area_dilatation_modulus", "bending_modulus"}) {
    const auto& v = r.properties.at(k);
    const double truth = k[0] == 'a' ? *c.shell.area_dilatation_modulus : *c.shell.bending_modulus;
    ASSERT_TRUE(v.stderr_) << k;
    EXPECT_LT(std::abs(v.value - truth), 4 * *v.stderr_) << k;
    EXPECT_LT(*v.stderr_ / v.value, 0.1) << k;
  }
}

TEST(Estimate, ReissnerCubicOnAPolymerCapsuleGivesEAndH) {
  const auto c = capsule();
  const Shell s = shell_of(c);
  const auto F = [&](double dc) { return s.chi * s.R0 * as::reissner_cubic_17b(s.kb_hat, 0.5 * dc / s.R0, s.Y); };
  const auto r = estimate(curve_of(F, 0.6 * s.R0, 80), c, "reissner+cubic");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.fits[0].law, "17b");
  EXPECT_LT(rel(r.properties.at("youngs_modulus").value, *c.shell.youngs_modulus), 1e-5);
  EXPECT_LT(rel(r.properties.at("thickness").value, *c.shell.thickness), 1e-5);
}

TEST(Estimate, CubicRuleGivesChiOfACapsule) {
  const auto c = capsule();
  const Shell s = shell_of(c);
  const auto F = [&](double dc) { return s.chi * s.R0 * as::cubic_16b(0.5 * dc / s.R0); };
  const auto d = curve_of(F, 0.6 * s.R0, 50);
  const auto r = estimate(d, c);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.route, "cubic");
  EXPECT_EQ(r.fits[0].law, "16b");
  EXPECT_LT(rel(r.properties.at("youngs_modulus").value, *c.shell.youngs_modulus), 1e-9);
  // The same curve on the lipid form of the shell gives chi.
  afm::model::Case l = c;
  l.shell.youngs_modulus.reset();
  l.shell.thickness.reset();
  l.shell.area_dilatation_modulus = 2 * s.chi; // a wrong guess: the estimate does not use it
  l.shell.bending_modulus = s.kb;
  const auto rl = estimate(d, l, "cubic");
  ASSERT_TRUE(rl.ok()) << rl.reason;
  EXPECT_LT(rel(rl.properties.at("area_dilatation_modulus").value, s.chi), 1e-9);
}

TEST(Estimate, CubicRuleWithAGasCoreUsesEqn16a) {
  const auto c = lipid();
  const Shell s = shell_of(c);
  const auto F = [&](double dc) { return s.chi * s.R0 * as::cubic_16a(s.P0_hat, 0.5 * dc / s.R0); };
  const auto r = estimate(curve_of(F, 0.5 * s.R0, 50), c, "cubic");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.fits[0].law, "16a");
  EXPECT_LT(rel(r.properties.at("area_dilatation_modulus").value, s.chi), 1e-8);
}

TEST(Estimate, ApplyEstimateSetsTheEstimatedKeys) {
  const auto c = polymer();
  const Shell s = shell_of(c);
  const auto r = estimate(curve_of([&](double x) { return 1.1 * reissner_law(s)(x); }, 100e-9, 30), c, "reissner");
  const auto a = afm::analysis::apply_estimate(c, r);
  EXPECT_NEAR(*a.shell.youngs_modulus, 1.1 * *c.shell.youngs_modulus, 1e-6 * *c.shell.youngs_modulus);
  EXPECT_EQ(*a.shell.thickness, *c.shell.thickness);
  EstimateResult failed;
  failed.route = "reissner";
  failed.reason = "no data";
  EXPECT_THROW(afm::analysis::apply_estimate(c, failed), std::invalid_argument);
}

TEST(Estimate, JsonFollowsTheOutputContract) {
  const auto c = lipid();
  const Shell s = shell_of(c);
  const auto j = afm::analysis::estimate_json(estimate(curve_of(law_17a(s), 0.4 * s.R0, 80), c));
  for (const char* k : {"area_dilatation_modulus", "bending_modulus"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_TRUE(j[k]["value"].is_number()) << k;
    EXPECT_TRUE(j[k]["stderr"].is_number()) << k;
  }
  EXPECT_EQ(j["route"], "reissner+cubic");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["reason"], "");
  EXPECT_EQ(j["range_m"].size(), 2u);
  EXPECT_TRUE(j["r2"].is_number());
  EXPECT_EQ(j["fits"][0]["law"], "17a");
  EXPECT_TRUE(j["groups"]["kb_hat"].is_number());
}

TEST(Estimate, JsonCarriesTheFitStatisticsNoiseAndCorrelation) {
  // Issue 11 item 7: rms_N, aic, bic, noise_N and the properties' correlation, as fit.json has them.
  const auto c = lipid();
  const Shell s = shell_of(c);
  const double sigma = 0.01 * law_17a(s)(0.4 * s.R0);
  const int n = 200;
  const auto r = estimate(curve_of(law_17a(s), 0.4 * s.R0, n, sigma), c, "reissner+cubic");
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_TRUE(r.rms_N && r.aic && r.bic);
  EXPECT_NEAR(*r.rms_N / sigma, 1.0, 0.15); // the residuals are the noise put in
  EXPECT_EQ(r.fits[0].points, n);            // 17a over the whole curve: one fit, two coefficients
  const double rss = *r.rms_N * *r.rms_N * n;
  const double m2lnL = n * std::log(2 * std::numbers::pi * rss / n) + n;
  EXPECT_NEAR(*r.aic, m2lnL + 2 * 3, 1e-9 * std::abs(*r.aic));
  EXPECT_NEAR(*r.bic, m2lnL + 3 * std::log(double(n)), 1e-9 * std::abs(*r.bic));
  EXPECT_DOUBLE_EQ(r.noise_N, sigma);
  EXPECT_EQ(r.noise_source, "data");
  const auto j = afm::analysis::estimate_json(r);
  EXPECT_DOUBLE_EQ(j["rms_N"].get<double>(), *r.rms_N);
  EXPECT_DOUBLE_EQ(j["noise_N"].get<double>(), sigma);
  EXPECT_TRUE(j["aic"].is_number());
  EXPECT_TRUE(j["bic"].is_number());
  EXPECT_TRUE(j["fits"][0]["rms_N"].is_number());
  ASSERT_TRUE(j["correlation"].is_object());
  EXPECT_EQ(j["correlation"]["names"], nlohmann::json({"area_dilatation_modulus", "bending_modulus"}));
  const auto& m = j["correlation"]["matrix"];
  EXPECT_DOUBLE_EQ(m[0][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m[0][1].get<double>(), m[1][0].get<double>());
  // kb = (slope R0 / 4)^2 / chi and the slope and cubic coefficients anti-correlate: chi and kb
  // come out strongly anti-correlated.
  EXPECT_LT(m[0][1].get<double>(), -0.5);
  EXPECT_GT(m[0][1].get<double>(), -1.0);
}

TEST(Estimate, OneLawRouteHasItsOwnStatisticsAndATrivialCorrelation) {
  const auto c = polymer();
  const Shell s = shell_of(c);
  const double db = s.R0 * as::buckling_delta_c_15(s.h_hat);
  const auto r = estimate(curve_of(buckling_law(s), 3 * db, 600, 0.01 * buckling_law(s)(db)), c, "reissner+buckling");
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_EQ(r.fits.size(), 2u); // the buckling point is no least-squares fit of the force
  ASSERT_TRUE(r.fits[0].rss_N2 && r.rms_N);
  EXPECT_FALSE(r.fits[1].rss_N2);
  EXPECT_DOUBLE_EQ(*r.rms_N, std::sqrt(*r.fits[0].rss_N2 / r.fits[0].points));
  ASSERT_EQ(r.correlation_names, (std::vector<std::string>{"youngs_modulus", "thickness"}));
  // E from the slope and h (E ~ slope h^-2 at fixed slope): E and h anti-correlate
  EXPECT_LT(r.correlation[0][1], 0.0);
  const auto one = estimate(curve_of(reissner_law(s), 100e-9, 60, 1e-12), c, "reissner");
  ASSERT_TRUE(one.ok()) << one.reason;
  ASSERT_EQ(one.correlation.size(), 1u);
  EXPECT_DOUBLE_EQ(one.correlation[0][0], 1.0);
}

// ---- bad inputs ---------------------------------------------------------------------------

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EstimateErrors, UnknownRouteListsTheAllowedOnes) {
  const auto c = polymer();
  const auto m = message_of([&] { estimate(curve_of(reissner_law(shell_of(c)), 1e-7, 20), c, "hertz"); });
  EXPECT_NE(m.find("--route hertz"), std::string::npos) << m;
  EXPECT_NE(m.find("reissner+buckling"), std::string::npos) << m;
}

TEST(EstimateErrors, PolymerRouteOnALipidCaseNamesTheForm) {
  const auto c = lipid();
  const auto m = message_of([&] { estimate(curve_of(reissner_law(shell_of(c)), 1e-7, 20), c, "reissner+pogorelov"); });
  EXPECT_NE(m.find("polymer form"), std::string::npos) << m;
  EXPECT_NE(m.find("allowed for it"), std::string::npos) << m;
}

TEST(EstimateErrors, DeltaCThatDoesNotRiseIsBadInput) {
  const auto c = polymer();
  auto d = curve_of(reissner_law(shell_of(c)), 1e-7, 20);
  std::swap(d.delta_c[5], d.delta_c[6]);
  const auto m = message_of([&] { estimate(d, c, "reissner"); });
  EXPECT_NE(m.find("does not rise"), std::string::npos) << m;
}

TEST(EstimateErrors, TooFewPointsFailsWithTheCount) {
  const auto c = polymer();
  const auto r = estimate(curve_of(reissner_law(shell_of(c)), 1e-7, 4), c, "reissner");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("too few points in the Reissner range: 4"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.properties.empty());
  const auto j = afm::analysis::estimate_json(r);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_FALSE(j.contains("youngs_modulus"));
}

TEST(EstimateErrors, NoBucklingPointFails) {
  const auto c = polymer();
  const auto d = curve_of(reissner_law(shell_of(c)), 1e-7, 50);
  const auto r = estimate(d, c, "reissner+buckling");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("no buckling point"), std::string::npos) << r.reason;
  EXPECT_EQ(afm::analysis::default_route(d, c), "reissner");
}

TEST(EstimateErrors, NoUpturnFailsTheCubicRoutes) {
  const auto c = lipid();
  const auto d = curve_of([](double x) { return 0.02 * x - 1e5 * x * x * x; }, 0.2 * c.shell.radius, 50);
  const auto r = estimate(d, c, "reissner+cubic");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("cubic coefficient is not positive"), std::string::npos) << r.reason;
}

TEST(EstimateErrors, UpturnBeyondTheGasFails) {
  const auto c = lipid();
  const Shell s = shell_of(c);
  // A liquid core's cubic law with chi 20 times the gas's reach at 1 atm.
  const auto F = [&](double dc) { return 20 * s.chi * s.R0 * as::cubic_16b(0.5 * dc / s.R0); };
  const auto r = estimate(curve_of(F, 0.4 * s.R0, 50), c, "cubic");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("stiffer than the gas"), std::string::npos) << r.reason;
}

TEST(EstimateErrors, NoLinearRangeFails) {
  const auto c = polymer();
  // Alternating jumps far above the stated noise: no five points on a line.
  DeformationData d;
  for (int i = 1; i <= 30; ++i) {
    d.delta_c.push_back(i * 1e-9);
    d.force.push_back((i % 2 ? 1.0 : 3.0) * i * 1e-10);
  }
  d.noise = 1e-15;
  const auto r = estimate(d, c, "reissner");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("no initial linear (Reissner) range"), std::string::npos) << r.reason;
}

TEST(EstimateErrors, RowsBeforeContactAreLeftOutWithANote) {
  const auto c = polymer();
  auto d = curve_of(reissner_law(shell_of(c)), 1e-7, 30);
  d.delta_c.insert(d.delta_c.begin(), {-2e-9, -1e-9});
  d.force.insert(d.force.begin(), {-1e-12, -1e-12});
  const auto r = estimate(d, c, "reissner");
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("2 rows before the contact point"), std::string::npos) << r.notes[0];
  EXPECT_LT(rel(r.properties.at("youngs_modulus").value, *c.shell.youngs_modulus), 1e-9);
}

// ---- the pieces ---------------------------------------------------------------------------

TEST(EstimatePieces, NoiseFromScatterIgnoresCurvature) {
  std::vector<double> x, y, yn;
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 400; ++i) {
    x.push_back(i * 1e-9 * (1 + 0.3 * std::sin(i)));
    if (i) x[i] = std::max(x[i], x[i - 1] + 1e-12);
    y.push_back(1e-2 * x[i] + 1e6 * x[i] * x[i]);
    yn.push_back(y.back() + 1e-10 * g(rng));
  }
  using afm::analysis::estimate_detail::noise_from_scatter;
  EXPECT_LT(noise_from_scatter(x, y), 1e-16);
  EXPECT_NEAR(noise_from_scatter(x, yn), 1e-10, 0.12e-10);
}

TEST(EstimatePieces, DenseCurvesAreBinnedForTheRules) {
  // 5000 noisy points give the estimate of the 100 bins within the fit's standard error.
  const auto c = polymer();
  const Shell s = shell_of(c);
  const double fmax = reissner_law(s)(100e-9);
  const auto r = estimate(curve_of(reissner_law(s), 100e-9, 5000, 0.05 * fmax), c, "reissner");
  ASSERT_TRUE(r.ok()) << r.reason;
  const auto& E = r.properties.at("youngs_modulus");
  EXPECT_EQ(r.fits[0].points, 5000);
  EXPECT_LT(std::abs(E.value - *c.shell.youngs_modulus), 4 * *E.stderr_);
}

} // namespace
