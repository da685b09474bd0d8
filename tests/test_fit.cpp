// The fit's machinery on a cheap known model (analysis/fit.hpp): the curve source is eqn (17b),
// F = chi R0 [8 sqrt(kb^) Delta + 4 pi Delta^3] (Delta = Delta_C / 2R0), so that a whole fit runs
// in milliseconds; log-parameter transforms and error propagation; the statistics; bad inputs.
// The round trip with simulated curves is tests/test_fit_roundtrip_slow.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "analysis/fit.hpp"
#include "model/asymptotes.hpp"
#include "model/model.hpp"
#include "problems/cases.hpp"
#include "problems/cli.hpp"
#include "sim/case_keys.hpp"

namespace afm {
namespace {

using analysis::FitOptions;
namespace as = model::asymptotes;

/// Eqn (17b) on 200 points from 0 to max_deformation; `with_approach` adds a linear attractive
/// branch down to -20 nm (F = -1e-11 N/nm x |Delta_C|).
sim::SimulatedCurve law_17b(const model::Case& c, bool with_approach = false) {
  const model::Model m = model::make_model(c);
  sim::SimulatedCurve s;
  const double R0 = m.scales.length, Fs = m.scales.force();
  for (int i = 0; i <= 200; ++i) {
    const double d = c.run.max_deformation * i / 200.0;
    s.delta_c_m.push_back(d);
    s.force_N.push_back(Fs * as::reissner_cubic_17b(m.groups.kb_hat, d / (2 * R0)));
  }
  if (with_approach)
    for (int i = 0; i < 10; ++i) {
      const double d = -20e-9 * (10 - i) / 10.0;
      s.approach_delta_c_m.push_back(d);
      s.approach_force_N.push_back(1e-2 * d);
    }
  s.complete = true;
  return s;
}

analysis::CurveSource law_source(bool with_approach = false) {
  analysis::CurveSource src;
  src.simulate = [with_approach](const model::Case& c) { return law_17b(c, with_approach); };
  return src;
}

/// Rows of eqn (17b) for `truth` at Delta_C = d_i - d0 (the data's contact point is late by d0:
/// F_data(Delta_C) = F_model(Delta_C + d0)), with Gaussian noise of `noise` x F_max.
analysis::DeformationData law_data(const model::Case& truth, int rows, double top, double d0, double noise,
                                   unsigned seed = 7, double bottom = 0) {
  model::Case c = truth;
  c.run.max_deformation = top + std::abs(d0) + 1e-7;
  const sim::SimulatedCurve s = law_17b(c);
  analysis::DeformationData d;
  d.source = "law_17b";
  d.kind = "deformation-csv";
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double fmax = *s.force_at(top);
  for (int i = 0; i < rows; ++i) {
    const double x = bottom + (top - bottom) * (i + 1) / rows;
    d.delta_c.push_back(x);
    d.force.push_back(s.force_at(x + d0).value_or(0.0) + noise * fmax * gauss(rng));
  }
  return d;
}

model::Case lipid() {
  model::Case c = testcases::soft_shell(); // chi = 0.2 N/m, kb = 5e-16 N m, R0 = 2 um
  c.run.max_deformation = 400e-9;
  return c;
}

FitOptions options(std::vector<std::string> free, bool contact = true) {
  FitOptions o;
  o.free = std::move(free);
  o.fit_contact = contact;
  o.start = "case";
  o.source = law_source();
  return o;
}

TEST(FitMachinery, RecoversBothModuliAndTheContactShiftFromNoisyData) {
  const model::Case truth = lipid();
  const auto data = law_data(truth, 100, 400e-9, 6e-9, 0.01);
  model::Case start = truth; // 40 % and 35 % off
  sim::set_key(start, "area_dilatation_modulus", 0.2 * 1.4);
  sim::set_key(start, "bending_modulus", 5e-16 * 0.65);
  const auto r = analysis::fit(data, start, options({"area_dilatation_modulus", "bending_modulus"}));
  ASSERT_TRUE(r.converged()) << r.reason;
  ASSERT_EQ(r.values.size(), 3u);
  const double truths[] = {0.2, 5e-16, 6e-9};
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(r.values[k].stderr_) << r.values[k].name;
    EXPECT_LT(std::abs(r.values[k].value - truths[k]), 4 * *r.values[k].stderr_) << r.values[k].name;
  }
  EXPECT_NEAR(r.values[0].value, 0.2, 0.02 * 0.2);
  EXPECT_LT(*r.values[1].stderr_ / 5e-16, 0.1); // kb trades against the contact shift (rho = -0.8): ~5 %
  EXPECT_GT(r.stats.r2, 0.99);
  EXPECT_EQ(r.noise_source, "residual");
  EXPECT_NEAR(r.noise_N / (0.01 * data.force.back()), 1.0, 0.2); // 1 % of F_max came back as the residual
  // chi and kb from (17b) are anti-correlated (both raise the force) but separable
  ASSERT_EQ(r.correlation.size(), 3u);
  EXPECT_LT(std::abs(r.correlation[0][1]), 0.99);
  EXPECT_DOUBLE_EQ(r.correlation[1][1], 1.0);
  EXPECT_GT(r.curves, r.iterations);
  ASSERT_FALSE(r.profile.is_null());
  for (const auto& p : r.profile["points"]) // near-linear model: delta chi^2 ~ t^2
    EXPECT_NEAR(p["delta_chi2"].get<double>(), std::pow(p["t_sigma"].get<double>(), 2), 0.3 * std::pow(p["t_sigma"].get<double>(), 2));
}

TEST(FitMachinery, ExactDataComeBackExactlyWithAndWithoutTheContactShift) {
  const model::Case truth = lipid();
  const auto data = law_data(truth, 60, 300e-9, 0.0, 0.0);
  model::Case start = truth;
  sim::set_key(start, "bending_modulus", 5e-16 * 1.5);
  for (bool contact : {false, true}) {
    const auto r = analysis::fit(data, start, options({"bending_modulus"}, contact));
    ASSERT_TRUE(r.converged()) << r.reason;
    EXPECT_NEAR(r.values[0].value / 5e-16, 1.0, 1e-6) << "contact " << contact;
    if (contact) EXPECT_LT(std::abs(r.values[1].value), 1e-13);
    EXPECT_LT(r.stats.rms, 1e-6 * data.force.back());
  }
}

TEST(FitMachinery, StandardErrorIsTheLinearRegressionsInTheReissnerLaw) {
  // F = 4 sqrt(chi kb) Delta_C / R0 only (no cubic term: Reissner's line). With kb free, the fit
  // is a line through 0 in sqrt(kb): sigma_kb / kb = 2 sigma_slope / slope.
  model::Case truth = lipid();
  analysis::CurveSource line;
  line.simulate = [](const model::Case& c) {
    const model::Model m = model::make_model(c);
    sim::SimulatedCurve s;
    for (int i = 0; i <= 50; ++i) {
      const double d = c.run.max_deformation * i / 50.0;
      s.delta_c_m.push_back(d);
      s.force_N.push_back(m.scales.force() * as::reissner_13b(m.groups.kb_hat, d / m.scales.length));
    }
    s.complete = true;
    return s;
  };
  analysis::DeformationData data;
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double slope = 4 * std::sqrt(0.2 * 5e-16) / 2e-6;
  for (int i = 1; i <= 40; ++i) {
    data.delta_c.push_back(5e-9 * i);
    data.force.push_back(slope * 5e-9 * i + 2e-11 * gauss(rng));
  }
  FitOptions o = options({"bending_modulus"}, false);
  o.source = line;
  const auto r = analysis::fit(data, truth, o);
  ASSERT_TRUE(r.converged()) << r.reason;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < data.delta_c.size(); ++i) sxx += data.delta_c[i] * data.delta_c[i], sxy += data.delta_c[i] * data.force[i];
  const double s = sxy / sxx;
  double rss = 0;
  for (std::size_t i = 0; i < data.delta_c.size(); ++i) rss += std::pow(data.force[i] - s * data.delta_c[i], 2);
  const double sigma_s = std::sqrt(rss / (data.delta_c.size() - 1) / sxx);
  const double kb = std::pow(s * 2e-6 / 4, 2) / 0.2;
  ASSERT_TRUE(r.values[0].stderr_);
  EXPECT_NEAR(r.values[0].value, kb, 0.02 * *r.values[0].stderr_); // stopped within 0.01 sigma
  EXPECT_NEAR(*r.values[0].stderr_ / kb, 2 * sigma_s / s, 1e-4 * 2 * sigma_s / s);
  // chi and kb together on the line: only chi kb is pinned, J^T J is singular
  o.free = {"area_dilatation_modulus", "bending_modulus"};
  const auto both = analysis::fit(data, truth, o);
  EXPECT_FALSE(both.values[0].stderr_);
  EXPECT_TRUE(both.correlation.empty());
  EXPECT_NEAR(std::sqrt(both.values[0].value * both.values[1].value) / std::sqrt(0.2 * kb), 1.0, 1e-5);
}

TEST(FitMachinery, WeakDirectionOfAPolymerShellIsEhSquared) {
  // Polymer form: (17b) gives E h^2 from the line and E h from the cubic; over 60 nm on a 5 um
  // shell the cubic term is small, so E h^2 = const is the weak direction.
  model::Case truth = testcases::reissner_shell(1e-5);
  truth.run.max_deformation = 60e-9;
  const double E = *truth.shell.youngs_modulus, h = *truth.shell.thickness;
  const auto data = law_data(truth, 50, 60e-9, 0.0, 0.003);
  model::Case start = truth;
  sim::set_key(start, "youngs_modulus", 0.7 * E);
  sim::set_key(start, "thickness", 1.2 * h);
  const auto r = analysis::fit(data, start, options({"youngs_modulus", "thickness"}, false));
  ASSERT_TRUE(r.converged()) << r.reason;
  ASSERT_FALSE(r.profile.is_null());
  EXPECT_LT(r.profile["angle_to_E_h2_constant_deg"].get<double>(), 2.0) << r.profile.dump();
  EXPECT_GT(r.profile["eigenvalue_ratio"].get<double>(), 100.0);
  EXPECT_NEAR(r.values[0].value * r.values[1].value * r.values[1].value / (E * h * h), 1.0, 0.01);
}

TEST(FitMachinery, FiniteDifferencesAgreeWithTheLawsDerivative) {
  // d F / d kb of (17b) at fixed Delta_C is F_Reissner / (2 kb).
  const model::Case c = lipid();
  const sim::SimulatedCurve s = law_17b(c);
  const std::vector<double> t{50e-9, 150e-9, 300e-9};
  std::vector<std::vector<double>> fwd, ctr;
  std::string why;
  const auto src = law_source();
  ASSERT_TRUE(analysis::finite_difference_derivatives(src.simulate, 1e-4)(c, {"bending_modulus"}, s, t, fwd, why)) << why;
  ASSERT_TRUE(analysis::finite_difference_derivatives(src.simulate, 1e-4, true)(c, {"bending_modulus"}, s, t, ctr, why));
  const model::Model m = model::make_model(c);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double exact = m.scales.force() * as::reissner_13b(m.groups.kb_hat, t[i] / 2e-6) / (2 * 5e-16);
    EXPECT_NEAR(fwd[0][i] / exact, 1.0, 1e-4);
    EXPECT_NEAR(ctr[0][i] / exact, 1.0, 1e-7);
  }
}

TEST(FitMachinery, AFailingTrialCurveIsASmallerStepNotAFailure) {
  const model::Case truth = lipid();
  const auto data = law_data(truth, 50, 400e-9, 0.0, 0.005);
  FitOptions o = options({"area_dilatation_modulus"}, false);
  int calls = 0;
  // Curves: 1 the start, 2 its finite difference, 3 the first trial point: that one stops early.
  o.source.simulate = [&calls](const model::Case& c) {
    sim::SimulatedCurve s = law_17b(c);
    if (++calls == 3) {
      s.delta_c_m.resize(20), s.force_N.resize(20);
      s.complete = false;
      s.reason = "Newton failed (test)";
    }
    return s;
  };
  model::Case start = truth;
  sim::set_key(start, "area_dilatation_modulus", 0.35);
  const auto r = analysis::fit(data, start, o);
  ASSERT_TRUE(r.converged()) << r.reason;
  EXPECT_NEAR(r.values[0].value, 0.2, 0.01);
  EXPECT_EQ(r.failed_curves, 1);
  EXPECT_EQ(r.curves, calls);
  // an exception inside the source is caught inside GSL's callbacks the same way
  calls = 0;
  o.source.simulate = [&calls](const model::Case& c) -> sim::SimulatedCurve {
    if (++calls == 3) throw std::runtime_error("solver exploded (test)");
    return law_17b(c);
  };
  const auto thrown = analysis::fit(data, start, o);
  EXPECT_TRUE(thrown.converged()) << thrown.reason;
  EXPECT_EQ(thrown.failed_curves, 1);
  // a start the solver cannot trace is a failed fit with the reason, not an exception
  o.source.simulate = [](const model::Case& c) {
    sim::SimulatedCurve s = law_17b(c);
    s.delta_c_m.resize(20), s.force_N.resize(20);
    s.complete = false;
    s.reason = "Newton failed (test)";
    return s;
  };
  const auto bad = analysis::fit(data, start, o);
  EXPECT_EQ(bad.status, "failed");
  EXPECT_NE(bad.reason.find("start curve failed"), std::string::npos) << bad.reason;
  EXPECT_NE(bad.reason.find("Newton failed (test)"), std::string::npos) << bad.reason;
  EXPECT_EQ(analysis::fit_json(bad)["r2"], nullptr);
  EXPECT_TRUE(analysis::fit_json(bad)["area_dilatation_modulus"]["value"].is_null()); // nothing was fitted
  EXPECT_TRUE(analysis::fit_json(bad)["area_dilatation_modulus"]["start"].is_number());
}

TEST(FitMachinery, RowsBeforeContactUseTheApproachOrAreLeftOut) {
  const model::Case truth = lipid();
  auto data = law_data(truth, 50, 300e-9, 0.0, 0.0, 7, -15e-9); // rows from -15 nm
  for (std::size_t i = 0; i < data.delta_c.size(); ++i)
    if (data.delta_c[i] < 0) data.force[i] = 1e-2 * data.delta_c[i]; // the approach law_17b draws
  FitOptions o = options({"bending_modulus"}, false);
  const auto without = analysis::fit(data, truth, o);
  ASSERT_TRUE(without.converged());
  const int before = static_cast<int>(std::count_if(data.delta_c.begin(), data.delta_c.end(), [](double x) { return x < 0; }));
  ASSERT_GT(before, 0);
  EXPECT_EQ(without.stats.n, 50 - before);
  ASSERT_FALSE(without.notes.empty());
  EXPECT_NE(without.notes.back().find("left out"), std::string::npos);
  o.source = law_source(true);
  const auto with = analysis::fit(data, truth, o);
  EXPECT_EQ(with.stats.n, 50);
  EXPECT_NEAR(with.values[0].value / 5e-16, 1.0, 1e-6);
}

TEST(FitMachinery, RangeRestrictsTheRows) {
  const model::Case truth = lipid();
  const auto data = law_data(truth, 100, 400e-9, 0.0, 0.0);
  FitOptions o = options({"bending_modulus"}, false);
  o.range = analysis::parse_range("0:150nm");
  const auto r = analysis::fit(data, truth, o);
  EXPECT_EQ(r.stats.n, 37); // rows at 4, 8, ..., 148 nm
  EXPECT_NEAR(r.range_m[1], 148e-9, 1e-15);
  const std::string csv = analysis::fit_csv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 101);
  EXPECT_NE(csv.find(",0\n"), std::string::npos); // rows outside the range are marked
  const nlohmann::json j = analysis::fit_json(r);
  EXPECT_NEAR(j["bending_modulus"]["value"].get<double>(), 5e-16, 1e-21);
  EXPECT_TRUE(j["contact_offset_m"]["fixed"].get<bool>());
  EXPECT_EQ(j["free"][0], "bending_modulus");
  EXPECT_EQ(j["status"], "converged");
  EXPECT_FALSE(j["spring_constant"]["assessed"].get<bool>()); // two-column data: no k
}

TEST(FitMachinery, SpringConstantEffectScalesTheReissnerProduct) {
  // Forces scaled by 1 + eps: on the Reissner line sqrt(chi kb) scales by 1 + eps, so kb with
  // chi fixed by (1 + eps)^2, to first order 1 + 2 eps.
  const model::Case truth = lipid();
  auto data = law_data(truth, 40, 60e-9, 0.0, 0.0);
  data.spring_constant = 0.1;
  const auto r = analysis::fit(data, truth, options({"bending_modulus"}, false));
  ASSERT_TRUE(r.spring_constant["assessed"].get<bool>());
  const double rel = r.spring_constant["effect"]["bending_modulus"]["relative_change"].get<double>();
  EXPECT_NEAR(rel, 2 * 0.15, 0.02);
}

TEST(FitMachinery, FitsOnParallelThreadsGiveTheSequentialAnswers) {
  // A folder of curves fits on a pool of threads (app/curve_batch.hpp): GSL's error handler is
  // set once per process, each fit has its own workspace, so threads change no answer.
  const model::Case truth = lipid();
  model::Case start = truth;
  sim::set_key(start, "area_dilatation_modulus", 0.3);
  const FitOptions o = options({"area_dilatation_modulus", "bending_modulus"});
  std::vector<analysis::DeformationData> data;
  for (unsigned seed = 1; seed <= 4; ++seed) data.push_back(law_data(truth, 60, 400e-9, 3e-9, 0.01, seed));
  std::vector<analysis::FitResult> sequential, parallel(data.size());
  for (const auto& d : data) sequential.push_back(analysis::fit(d, start, o));
  std::vector<std::thread> pool;
  for (std::size_t i = 0; i < data.size(); ++i)
    pool.emplace_back([&, i] { parallel[i] = analysis::fit(data[i], start, o); });
  for (auto& t : pool) t.join();
  for (std::size_t i = 0; i < data.size(); ++i) {
    ASSERT_TRUE(sequential[i].converged()) << sequential[i].reason;
    EXPECT_EQ(analysis::fit_json(parallel[i]).dump(), analysis::fit_json(sequential[i]).dump()) << i;
  }
  EXPECT_NE(sequential[0].values[0].value, sequential[1].values[0].value); // different data, different answers
}

TEST(FitOutput, JsonFollowsTheContract) {
  const model::Case truth = lipid();
  const auto data = law_data(truth, 60, 400e-9, 3e-9, 0.01);
  FitOptions o = options({"area_dilatation_modulus", "bending_modulus"});
  const nlohmann::json j = analysis::fit_json(analysis::fit(data, truth, o));
  for (const char* k : {"area_dilatation_modulus", "bending_modulus", "contact_offset_m"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_TRUE(j[k]["value"].is_number()) << k;
    EXPECT_TRUE(j[k]["stderr"].is_number()) << k;
  }
  EXPECT_EQ(j["free"], nlohmann::json({"area_dilatation_modulus", "bending_modulus"}));
  EXPECT_TRUE(j["route"].is_null()); // --start case: no estimator route
  ASSERT_EQ(j["range_m"].size(), 2u);
  for (const char* k : {"r2", "aic", "bic", "rms_N", "noise_N"}) EXPECT_TRUE(j[k].is_number()) << k;
  EXPECT_EQ(j["correlation"]["names"], nlohmann::json({"area_dilatation_modulus", "bending_modulus", "contact_offset_m"}));
  EXPECT_EQ(j["correlation"]["matrix"].size(), 3u);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_TRUE(j["reason"].is_string());
  o.start = "estimate";
  o.route = "reissner+cubic";
  const nlohmann::json e = analysis::fit_json(analysis::fit(data, truth, o));
  EXPECT_EQ(e["route"], "reissner+cubic");
  EXPECT_EQ(e["start"]["route"], "reissner+cubic");
}

TEST(FitParameters, LogTransformsKeepTheSignAndPropagateErrors) {
  model::Case c = lipid();
  c.cantilever.potential = c.substrate.potential = model::PotentialKind::Hamaker;
  c.cantilever.hamaker = c.substrate.hamaker = -1e-20;
  const auto kb = analysis::free_parameter(c, "bending_modulus");
  EXPECT_EQ(kb.transform, analysis::Transform::Log);
  EXPECT_DOUBLE_EQ(analysis::to_internal(kb, 5e-16), 0.0);
  EXPECT_NEAR(analysis::to_value(kb, std::log(2.0)), 1e-15, 1e-28);
  EXPECT_GT(analysis::to_value(kb, -50.0), 0.0); // no step makes it invalid
  const auto A = analysis::free_parameter(c, "hamaker");
  EXPECT_EQ(A.transform, analysis::Transform::NegativeLog);
  EXPECT_LT(analysis::to_value(A, 30.0), 0.0);
  EXPECT_NEAR(analysis::to_value(A, analysis::to_internal(A, -3e-20)), -3e-20, 1e-33);
  const auto nu = analysis::free_parameter(c, "shell.poisson_ratio");
  EXPECT_EQ(nu.key, "poisson_ratio");
  EXPECT_EQ(nu.transform, analysis::Transform::Linear);
  const auto g = analysis::free_parameter(c, "surface_tension"); // 0: the shell's chi as its scale
  EXPECT_DOUBLE_EQ(g.scale, 0.2);
  // a key that is at least 1 is held as ln(value - 1): no step takes it below 1, and a strain
  // of 1e-5 steps by its own size, not by 1e-4 of the stretch
  c.effects.prestretch = 1 + 1e-5;
  const auto pre = analysis::free_parameter(c, "prestretch");
  EXPECT_EQ(pre.transform, analysis::Transform::LogAboveOne);
  EXPECT_DOUBLE_EQ(analysis::to_internal(pre, 1 + 1e-5), 0.0);
  EXPECT_GE(analysis::to_value(pre, -60.0), 1.0);
  EXPECT_NEAR(analysis::to_value(pre, std::log(3.0)) - 1, 3e-5, 1e-15); // 1 + 1e-5 is not exact in binary
  EXPECT_NEAR(analysis::value_per_internal(pre, 0.3), pre.scale * std::exp(0.3), 1e-20);
  EXPECT_NEAR(analysis::value_per_internal(pre, 0.3), (analysis::to_value(pre, 0.3 + 1e-4) - analysis::to_value(pre, 0.3 - 1e-4)) / 2e-4,
              1e-6 * pre.scale);
  c.effects.prestretch = 1.0;
  EXPECT_THROW(analysis::free_parameter(c, "prestretch"), std::invalid_argument); // ln(0)
  // d value / dx against a central difference, for the delta-method standard error
  for (const auto& p : {kb, A, nu}) {
    const double x = 0.3, h = 1e-6;
    EXPECT_NEAR(analysis::value_per_internal(p, x), (analysis::to_value(p, x + h) - analysis::to_value(p, x - h)) / (2 * h),
                1e-8 * std::abs(analysis::value_per_internal(p, x)));
  }
}

TEST(FitStatistics, KnownCase) {
  const auto s = analysis::fit_statistics({1, 2, 3, 4}, {1.1, 1.9, 3.2, 3.8}, 1);
  EXPECT_NEAR(s.rss, 0.1, 1e-15);
  EXPECT_NEAR(s.r2, 0.98, 1e-14);
  EXPECT_NEAR(s.rms, 0.15811388300841897, 1e-15);
  EXPECT_NEAR(s.s2, 0.1 / 3, 1e-15);
  EXPECT_NEAR(s.aic, 0.5959904491816364, 1e-12);
  EXPECT_NEAR(s.bic, -0.6314208285785825, 1e-12);
  EXPECT_THROW(analysis::fit_statistics({1, 2}, {1, 2}, 2), std::invalid_argument);
  EXPECT_THROW(analysis::fit_statistics({1, 2}, {1}, 0), std::invalid_argument);
}

TEST(FitRange, Syntax) {
  auto r = analysis::parse_range("0:150nm");
  EXPECT_DOUBLE_EQ(*r.from, 0.0);
  EXPECT_NEAR(*r.to, 150e-9, 1e-21);
  r = analysis::parse_range("20 nm:1.5um");
  EXPECT_NEAR(*r.from, 20e-9, 1e-21);
  EXPECT_NEAR(*r.to, 1.5e-6, 1e-18);
  r = analysis::parse_range(":150nm");
  EXPECT_FALSE(r.from);
  r = analysis::parse_range("-10nm:");
  EXPECT_NEAR(*r.from, -10e-9, 1e-21);
  EXPECT_FALSE(r.to);
  r = analysis::parse_range("0:1.5e-7");
  EXPECT_NEAR(*r.to, 1.5e-7, 1e-21);
  r = analysis::parse_range("10:1e2 nm");
  EXPECT_NEAR(*r.from, 10e-9, 1e-21);
  auto message = [](const std::string& text) {
    try {
      analysis::parse_range(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("150nm").find("allowed: FROM:TO"), std::string::npos);
  EXPECT_NE(message("1:2:3").find("allowed: FROM:TO"), std::string::npos);
  EXPECT_NE(message(":").find("both ends empty"), std::string::npos);
  EXPECT_NE(message("150nm:0").find("FROM must be below TO"), std::string::npos);
  EXPECT_NE(message("0:150 N").find("length"), std::string::npos) << message("0:150 N");
  EXPECT_NE(message("a:150nm").find("--range"), std::string::npos);
}

std::string fit_error(const analysis::DeformationData& data, const model::Case& c, const FitOptions& o) {
  try {
    analysis::fit(data, c, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(FitBadInput, EachGetsItsOwnMessage) {
  const model::Case c = lipid();
  const auto data = law_data(c, 30, 300e-9, 0.0, 0.0);
  auto with = [&](auto change) {
    FitOptions o = options({"bending_modulus"});
    change(o);
    return fit_error(data, c, o);
  };
  EXPECT_NE(with([](FitOptions& o) { o.free = {"young"}; }).find("allowed: radius, youngs_modulus"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.free = {"youngs_modulus"}; }).find("lipid"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.free = {"tip_radius"}; }).find("sphere"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.free = {}; }).find("no key given"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.free = {"bending_modulus", "shell.bending_modulus"}; }).find("same parameter"),
            std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.free = {"w0", "cantilever.w0"}; }).find("same parameter"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.free = {"surface_tension", "hamaker"}; }).find("hamaker"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.range = analysis::parse_range("1um:2um"); }).find("no row"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.range = analysis::parse_range("0:20nm"); }).find("rows in the range"),
            std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.range = analysis::parse_range("-1um:-1nm"); }).find("no row"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.max_iterations = 0; }).find("--max-iterations"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.start = "guess"; }).find("allowed: estimate, case"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.fd_step = 0.5; }).find("finite-difference step"), std::string::npos);
  EXPECT_NE(with([](FitOptions& o) { o.spring_constant_uncertainty = 1.5; }).find("spring-constant"), std::string::npos);
  model::Case broken = c;
  broken.shell.radius = -1;
  EXPECT_NE(fit_error(data, broken, options({"bending_modulus"})), "no error");
  analysis::DeformationData empty;
  EXPECT_NE(fit_error(empty, c, options({"bending_modulus"})).find("no rows"), std::string::npos);
}

TEST(FitCli, BadInputIsExitCode2WithTheReason) {
  const std::string dir = testcases::scratch_dir("fit_cli");
  const std::string data = dir + "/d.csv";
  {
    std::ofstream f(data);
    f << "delta_c_nm,force_nN\n";
    for (int i = 0; i <= 20; ++i) f << 10 * i << "," << 0.05 * i << "\n";
  }
  const std::string cs = std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml";
  std::string out;
  auto run = [&](const std::string& args) { return testcases::run_afmshell("fit " + args, dir, out); };
  EXPECT_EQ(run(data + " --case " + cs + " --free chi --out " + dir + "/o"), 2);
  EXPECT_NE(out.find("allowed: radius, youngs_modulus"), std::string::npos) << out;
  EXPECT_EQ(run(data + " --case " + cs + " --free thickness --out " + dir + "/o"), 2);
  EXPECT_NE(out.find("lipid"), std::string::npos) << out;
  EXPECT_EQ(run(data + " --case " + cs + " --free bending_modulus --range 0-100nm --out " + dir + "/o"), 2);
  EXPECT_NE(out.find("FROM:TO"), std::string::npos) << out;
  EXPECT_EQ(run(data + " --case " + cs + " --free bending_modulus --range 5um:6um --out " + dir + "/o"), 2);
  EXPECT_NE(out.find("no row"), std::string::npos) << out;
  EXPECT_EQ(run(dir + "/missing.csv --case " + cs + " --free bending_modulus --out " + dir + "/o"), 2);
  EXPECT_NE(out.find("no such file"), std::string::npos) << out;
  EXPECT_EQ(run(data + " --case " + cs + " --free bending_modulus --max-iterations 0 --out " + dir + "/o"), 2);
  EXPECT_EQ(run(data + " --case " + cs + " --free bending_modulus"), 2); // --out is required
  EXPECT_EQ(run(data + " --case " + cs + " --free bending_modulus --spring-constant -1 --out " + dir + "/o"), 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/o/fit.json"));
}

} // namespace
} // namespace afm
