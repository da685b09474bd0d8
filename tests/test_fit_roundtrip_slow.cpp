// The fit's round trip without the inverse crime (issue 11, "What it must show"): curves
// generated with the FEM solver (200 elements, 40 points), sampled at 1000 rows with Gaussian
// noise of 1-2 % of F_max (fixed seeds), fitted with the shooting solver (odeint, 20-point
// curves) from starts 20-40 % off, the contact shift free: chi and kb for Definity and
// Abou-Saleh, E (h known) for PAH/PSS and biSphere below buckling, E and h for PAH/PSS through
// buckling. 200 elements agree with 800 to 1e-6 of F and noise-free FEM data come back to 1e-4
// in every parameter (the two solvers agree; 600 elements and 40-point curves gave the same
// fits to 4 digits at twice the cost), so what remains is statistical: the tolerances are 5 %
// and 4 standard errors, and the standard errors of these settings are 0.3-1.5 %
// (docs/fitting.md, "Round trips").
// Also: the forward-difference Jacobian against a central difference and against the curve's
// implicit-function derivatives (--jacobian ift), once.
// Also: `afmshell fit` end to end (the estimators' start, fit.json's contract, fit.csv, fit.png).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "analysis/fit.hpp"
#include "problems/cases.hpp"
#include "problems/cli.hpp"
#include "sim/case_keys.hpp"

namespace afm {
namespace {

/// `truth`'s curve from the FEM solver (200 elements, 40 points) at `rows` rows up to `top`,
/// with Gaussian noise of `noise` x F_max; `buckling` gets the FEM curve's buckling point.
analysis::DeformationData fem_data(model::Case truth, double top, int rows, double noise, unsigned seed,
                                   std::optional<double>* buckling = nullptr) {
  truth.run.solver = model::SolverKind::Fem;
  truth.run.segments = 200;
  truth.run.points = 40;
  truth.run.max_deformation = top * 1.02;
  const sim::SimulatedCurve s = sim::simulate(truth);
  EXPECT_TRUE(s.complete) << s.reason;
  if (buckling) *buckling = s.buckling_delta_c_m;
  analysis::DeformationData d;
  d.source = "fem";
  d.kind = "deformation-csv";
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double fmax = *s.force_at(top);
  for (int i = 1; i <= rows; ++i) {
    const double x = top * i / rows;
    d.delta_c.push_back(x);
    d.force.push_back(*s.force_at(x) + noise * fmax * gauss(rng));
  }
  return d;
}

analysis::FitOptions fit_options(std::vector<std::string> free) {
  analysis::FitOptions o;
  o.free = std::move(free);
  o.start = "case";
  o.curve_points = 20;
  o.profile_points = 0;
  return o;
}

void expect_recovered(const analysis::FitValue& v, double truth) {
  ASSERT_TRUE(v.stderr_) << v.name;
  std::printf("  %s = %.5g +- %.2g (truth %.5g, start %.5g)\n", v.name.c_str(), v.value, *v.stderr_, truth, v.start);
  EXPECT_NEAR(v.value / truth, 1.0, 0.05) << v.name << " = " << v.value << " +- " << *v.stderr_;
  EXPECT_LT(std::abs(v.value - truth), 4 * *v.stderr_) << v.name;
  EXPECT_LT(*v.stderr_ / truth, 0.02) << v.name;
}

TEST(FitRoundTrip, LipidShellChiAndKbFromAFemCurve) {
  model::Case truth = testcases::repo_case("definity_fig7"); // chi = 0.19 N/m, kb = 5.8e-16 N m
  truth.run.integrator = "odeint";
  const auto data = fem_data(truth, 400e-9, 1000, 0.01, 1);
  model::Case start = truth;
  sim::set_key(start, "area_dilatation_modulus", 0.19 * 1.4);
  sim::set_key(start, "bending_modulus", 5.8e-16 * 0.6);
  const auto r = analysis::fit(data, start, fit_options({"area_dilatation_modulus", "bending_modulus"}));
  ASSERT_TRUE(r.converged()) << r.reason;
  std::printf("  %d iterations, %d curves\n", r.iterations, r.curves);
  expect_recovered(r.values[0], 0.19);
  expect_recovered(r.values[1], 5.8e-16);
  EXPECT_LT(std::abs(r.values[2].value), 4 * *r.values[2].stderr_); // no contact shift was put in
  EXPECT_NEAR(r.noise_N / (0.01 * data.force.back()), 1.0, 0.1);
  EXPECT_LE(r.iterations, 10);
}

/// E alone (h known) from a FEM curve to `top` with 2 % noise, fitted from 0.65 E.
void expect_youngs_modulus_recovered(const std::string& stem, double E, double top, unsigned seed) {
  model::Case truth = testcases::repo_case(stem);
  truth.run.integrator = "odeint";
  const auto data = fem_data(truth, top, 1000, 0.02, seed);
  model::Case start = truth;
  sim::set_key(start, "youngs_modulus", E * 0.65);
  const auto r = analysis::fit(data, start, fit_options({"youngs_modulus"}));
  ASSERT_TRUE(r.converged()) << r.reason;
  std::printf("  %d iterations, %d curves\n", r.iterations, r.curves);
  expect_recovered(r.values[0], E);
}

TEST(FitRoundTrip, PolymerShellYoungsModulusBelowBuckling) {
  // pahpss_fig4: E = 252 MPa, h = 25 nm; buckling at Delta_C ~ 125 nm
  expect_youngs_modulus_recovered("pahpss_fig4", 252e6, 100e-9, 2);
}

TEST(FitRoundTrip, AbouSalehChiAndKbFromTheWholeCurve) {
  // chi and kb separate only far into the curve (1 % noise, 1000 rows): to Delta_C = 1 um chi
  // +- 10 %, correlation -0.998; to 1.3 um +- 3.2 %; to the case's end, 1.7 um, +- 1.5 % (kb
  // +- 0.7 %). The gas (PA^ = 23) stiffens the curve as chi's cubic term does: isobaric, the
  // same 1 um give chi +- 3.3 % (docs/fitting.md, "Round trips").
  model::Case truth = testcases::repo_case("lipid_abousaleh_fig9"); // chi = 7.7e-3 N/m, kb = 1.76e-15 N m
  truth.run.integrator = "odeint";
  const auto data = fem_data(truth, 1.7e-6, 1000, 0.01, 4);
  model::Case start = truth;
  sim::set_key(start, "area_dilatation_modulus", 7.7e-3 * 1.3);
  sim::set_key(start, "bending_modulus", 1.76e-15 * 0.7);
  const auto r = analysis::fit(data, start, fit_options({"area_dilatation_modulus", "bending_modulus"}));
  ASSERT_TRUE(r.converged()) << r.reason;
  std::printf("  %d iterations, %d curves\n", r.iterations, r.curves);
  expect_recovered(r.values[0], 7.7e-3);
  expect_recovered(r.values[1], 1.76e-15);
  EXPECT_LT(std::abs(r.values[2].value), 4 * *r.values[2].stderr_);
  EXPECT_NEAR(r.noise_N / (0.01 * data.force.back()), 1.0, 0.1);
}

TEST(FitRoundTrip, BiSphereYoungsModulusBelowBuckling) {
  // bisphere_table1a: E = 6 GPa, h = 36 nm; buckling at Delta_C ~ 177 nm
  expect_youngs_modulus_recovered("bisphere_table1a", 6e9, 150e-9, 5);
}

TEST(FitRoundTrip, PahPssYoungsModulusAndThicknessThroughBuckling) {
  // To 125 nm, 25 nm past buckling: E +- 1.0 %, h +- 0.36 % at 2 % noise, 1000 rows. Below
  // buckling (to 95 nm) the same fit gives E +- 3.9 %, h +- 2.3 %, correlation -0.996 (the
  // same isobaric: not the gas): the Reissner slope pins E h^2 and only the curve's bending
  // away from the line before the snap parts them. The buckling point (Delta ~ 2 h per pole,
  // eqn 15) pins h; E and h stay correlated (-0.98) but each is determined, and the weak
  // direction stays near E h^2 = const.
  model::Case truth = testcases::repo_case("pahpss_fig4"); // E = 252 MPa, h = 25 nm
  truth.run.integrator = "odeint";
  std::optional<double> buckling;
  const auto data = fem_data(truth, 125e-9, 1000, 0.02, 6, &buckling);
  ASSERT_TRUE(buckling);
  EXPECT_LT(*buckling, 0.85 * 125e-9); // a fifth of the rows past the snap
  model::Case start = truth;
  sim::set_key(start, "youngs_modulus", 252e6 * 1.2);
  sim::set_key(start, "thickness", 25e-9 * 0.9);
  const auto r = analysis::fit(data, start, fit_options({"youngs_modulus", "thickness"}));
  ASSERT_TRUE(r.converged()) << r.reason;
  std::printf("  %d iterations, %d curves\n", r.iterations, r.curves);
  expect_recovered(r.values[0], 252e6);
  expect_recovered(r.values[1], 25e-9);
  ASSERT_EQ(r.correlation.size(), 3u);
  // The weak direction of the (ln E, ln h) block of the covariance, against E h^2 = const.
  const double sE = *r.values[0].stderr_ / r.values[0].value, sh = *r.values[1].stderr_ / r.values[1].value;
  const double a = sE * sE, b = r.correlation[0][1] * sE * sh, d = sh * sh;
  const double lambda = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  const double vE = b, vh = lambda - a; // (C - lambda) v = 0
  const double angle = std::acos(std::abs(2 * vE - vh) / std::sqrt(5 * (vE * vE + vh * vh))) * 180 / M_PI;
  std::printf("  correlation E-h %.3f, weak direction %.1f deg from E h^2 = const\n", r.correlation[0][1], angle);
  EXPECT_LT(r.correlation[0][1], -0.9);
  EXPECT_LT(angle, 15);
}

TEST(FitRoundTrip, ForwardDifferencesAgreeWithCentralAndImplicitDerivatives) {
  // Step 1e-4 in ln E: truncation ~ 1e-4 x F''/F' relative, below the curves' own noise from
  // the moving point layout (docs/fitting.md); both must agree to 1e-3 of max |dF/d ln E|.
  model::Case c = testcases::repo_case("pahpss_fig4");
  c.run.integrator = "odeint";
  c.run.points = 40;
  c.run.max_deformation = 110e-9;
  const sim::SimulatedCurve s = sim::simulate(c);
  std::vector<double> t;
  for (int i = 1; i <= 20; ++i) t.push_back(5e-9 * i);
  const analysis::CurveFn plain = [](const model::Case& cs) { return sim::simulate(cs); };
  std::vector<std::vector<double>> fwd, ctr, ift;
  std::string why;
  const std::vector<std::string> keys{"youngs_modulus"};
  ASSERT_TRUE(analysis::finite_difference_derivatives(plain, 1e-4)(c, keys, s, t, fwd, why)) << why;
  ASSERT_TRUE(analysis::finite_difference_derivatives(plain, 1e-4, true)(c, keys, s, t, ctr, why)) << why;
  const analysis::CurveSource implicit = analysis::implicit_derivative_source(keys);
  const sim::SimulatedCurve sd = implicit.simulate(c);
  ASSERT_TRUE(implicit.derivatives(c, keys, sd, t, ift, why)) << why;
  double scale = 0;
  for (double d : ctr[0]) scale = std::max(scale, std::abs(d));
  ASSERT_GT(scale, 0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(fwd[0][i], ctr[0][i], 1e-3 * scale) << "Delta_C = " << t[i];
    EXPECT_NEAR(ift[0][i], ctr[0][i], 1e-3 * scale) << "Delta_C = " << t[i];
  }
}

TEST(FitRoundTrip, CommandWritesTheContract) {
  // afmshell fit end to end on a two-column file: the estimators' start, fit.json's contract,
  // fit.csv, fit.png, exit 0.
  const std::string dir = testcases::scratch_dir("fit_command");
  model::Case truth = testcases::repo_case("definity_fig7");
  truth.run.integrator = "odeint";
  const auto data = fem_data(truth, 200e-9, 80, 0.01, 3);
  {
    std::ofstream f(dir + "/data.csv");
    f << "delta_c_nm,force_nN\n";
    for (std::size_t i = 0; i < data.delta_c.size(); ++i) f << data.delta_c[i] * 1e9 << "," << data.force[i] * 1e9 << "\n";
  }
  std::string out;
  const int rc = testcases::run_afmshell("fit " + dir + "/data.csv --case " + std::string(AFM_SOURCE_DIR) +
                                             "/cases/definity_fig7.toml --free area_dilatation_modulus,bending_modulus "
                                             "--integrator odeint --points 30 --range 0:180nm --out " + dir + "/fit",
                                         dir, out);
  ASSERT_EQ(rc, 0) << out;
  const auto j = nlohmann::json::parse(testcases::slurp(dir + "/fit/fit.json"));
  for (const char* k : {"area_dilatation_modulus", "bending_modulus", "contact_offset_m"}) {
    EXPECT_TRUE(j[k]["value"].is_number()) << k;
    EXPECT_TRUE(j[k]["stderr"].is_number()) << k;
  }
  for (const char* k : {"free", "range_m", "r2", "aic", "bic", "rms_N", "noise_N", "correlation", "start", "iterations",
                        "curves", "status", "reason", "profile", "spring_constant"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["start"]["source"], "estimate") << j["start"].dump();
  EXPECT_LE(j["range_m"][1].get<double>(), 180e-9 * (1 + 1e-12));
  EXPECT_EQ(j["correlation"]["names"].size(), 3u);
  EXPECT_EQ(j["profile"]["points"].size(), 4u);
  EXPECT_NEAR(j["area_dilatation_modulus"]["value"].get<double>() / 0.19, 1.0,
              4 * j["area_dilatation_modulus"]["stderr"].get<double>() / 0.19);
  const std::string csv = testcases::slurp(dir + "/fit/fit.csv");
  EXPECT_EQ(csv.rfind("delta_c_m,force_N,model_N,residual_N,fitted\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 81);
  EXPECT_TRUE(std::filesystem::exists(dir + "/fit/fit.png")) << out;
}

} // namespace
} // namespace afm
