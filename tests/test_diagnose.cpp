// The gap diagnosis on known answers (analysis/diagnose.hpp): the noise floor from first
// differences and the hinge change point on synthetic residuals; the verdict with eqn (17b) as
// a cheap curve source, F = chi R0 [8 sqrt(kb^) Delta + 4 pi Delta^3], so that every fit runs in
// milliseconds. The FEM-generated cases are tests/test_diagnose_slow.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "analysis/diagnose.hpp"
#include "model/asymptotes.hpp"
#include "model/measurement_effects.hpp"
#include "model/model.hpp"
#include "problems/cases.hpp"

namespace afm {
namespace {

namespace as = model::asymptotes;

TEST(DiagnoseNoise, FirstDifferencesRecoverWhiteNoiseOnASmoothSignal) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.1);
  std::vector<double> v;
  for (int i = 0; i < 400; ++i) v.push_back(5 * std::sin(i * 0.01) + 3e-3 * i * i / 400 + g(rng));
  const analysis::NoiseEstimate e = analysis::pooled_noise(v, {}, {}); // the baseline's terms alone
  ASSERT_TRUE(e.sigma);
  EXPECT_NEAR(*e.sigma, 0.1, 0.01);
  EXPECT_EQ(e.baseline_terms + e.clipped, 399);
  EXPECT_FALSE(analysis::pooled_noise({1.0, 2.0}, {}, {}).sigma);
}

TEST(DiagnoseChangePoint, HingeOnsetFoundWithinItsInterval) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x, z;
  for (int i = 0; i < 100; ++i) {
    x.push_back(i / 100.0);
    z.push_back(g(rng) + (x.back() > 0.6 ? 30 * (x.back() - 0.6) : 0.0));
  }
  const analysis::ChangePoint cp = analysis::hinge_change_point(x, z);
  EXPECT_TRUE(cp.found);
  EXPECT_NEAR(cp.onset, 0.6, 0.06);
  EXPECT_LE(cp.lo, cp.onset);
  EXPECT_GE(cp.hi, cp.onset);
  EXPECT_LT(cp.lo, 0.62);
  EXPECT_GT(cp.hi, 0.58);
}

TEST(DiagnoseChangePoint, PureNoiseHasNone) {
  int found = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> x, z;
    for (int i = 0; i < 100; ++i) x.push_back(i), z.push_back(g(rng));
    found += analysis::hinge_change_point(x, z).found;
  }
  EXPECT_LE(found, 1);
}

// A prediction whose base keys are uncertain drifts coherently along the curve: residuals
// r = g(x) delta + noise with delta a 2-sigma error of the key. Read per row (z_i = r_i /
// sqrt(cov_ii)) the drift is a gap in nearly every draw; read against the full covariance it
// is none, while a hinge the key cannot make is still found where it is.
TEST(DiagnoseChangePoint, DriftWithinTheKeysUncertaintyIsNoGapButAHingeIs) {
  const int n = 100;
  const double c = 5.0; // the key's standard error, in force units per unit of g
  std::vector<double> x(n);
  Eigen::MatrixXd cov(n, n);
  for (int i = 0; i < n; ++i) x[std::size_t(i)] = i / double(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) cov(i, j) = (i == j) + c * c * x[std::size_t(i)] * x[std::size_t(i)] * x[std::size_t(j)] * x[std::size_t(j)];
  int per_row = 0, correlated = 0, hinges = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> r(n), z(n), hinge(n);
    for (int i = 0; i < n; ++i) {
      const double xi = x[std::size_t(i)];
      r[std::size_t(i)] = g(rng) + 2.0 * c * xi * xi;
      z[std::size_t(i)] = r[std::size_t(i)] / std::sqrt(cov(i, i));
      hinge[std::size_t(i)] = g(rng) + (xi > 0.6 ? 30 * (xi - 0.6) : 0.0);
    }
    per_row += analysis::hinge_change_point(x, z).found;
    correlated += analysis::hinge_change_point(x, r, cov).found;
    const analysis::ChangePoint h = analysis::hinge_change_point(x, hinge, cov);
    hinges += h.found && std::abs(h.onset - 0.6) <= 0.08;
  }
  EXPECT_GE(per_row, 15);
  EXPECT_LE(correlated, 1);
  EXPECT_GE(hinges, 18);
}

sim::SimulatedCurve law_17b(const model::Case& c) {
  const model::Model m = model::make_model(c);
  sim::SimulatedCurve s;
  const double R0 = m.scales.length, Fs = m.scales.force();
  for (int i = 0; i <= 200; ++i) {
    const double d = c.run.max_deformation * i / 200.0;
    s.delta_c_m.push_back(d);
    s.force_N.push_back(Fs * as::reissner_cubic_17b(m.groups.kb_hat, d / (2 * R0)));
  }
  s.complete = true;
  return s;
}

/// Rows of eqn (17b) for the soft shell to 300 nm, as an instrument with `me` reports them,
/// 2 % noise, 15 baseline rows before contact.
analysis::DeformationData law_data(const model::MeasurementEffects& me, unsigned seed = 11) {
  model::Case c = testcases::soft_shell();
  c.run.max_deformation = 320e-9;
  const sim::SimulatedCurve s = law_17b(c);
  const double fmax = *s.force_at(300e-9), noise = 0.02 * fmax;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  analysis::DeformationData d;
  d.source = "law_17b";
  for (int i = 0; i < 15; ++i) {
    const model::MeasuredPoint p = model::measure(me, -30e-9 + 2e-9 * i, 0.0);
    d.delta_c.push_back(p.delta), d.force.push_back(p.force + g(rng));
  }
  for (int i = 1; i <= 60; ++i) {
    const double x = 300e-9 * i / 60;
    const model::MeasuredPoint p = model::measure(me, x, *s.force_at(x));
    d.delta_c.push_back(p.delta), d.force.push_back(p.force + g(rng));
  }
  return d;
}

analysis::Diagnosis run(const analysis::DeformationData& data, std::vector<std::string> exclude = {},
                        std::vector<std::string> free = {}, int threads = 1) {
  model::Case c = testcases::soft_shell();
  c.shell.area_dilatation_modulus = 0.25; // the start is not the truth
  analysis::DiagnoseOptions o;
  o.physical = false;
  o.exclude = std::move(exclude);
  o.free = std::move(free);
  o.source.simulate = law_17b;
  o.threads = threads;
  return analysis::diagnose(data, c, o);
}

TEST(DiagnoseVerdict, ControlIsNone) {
  const analysis::Diagnosis d = run(law_data({}));
  ASSERT_EQ(d.status, "ok") << d.reason;
  EXPECT_EQ(d.verdict, "none") << d.verdict_reason;
  EXPECT_NEAR(d.base_chi2_dof, 1.0, 0.4);
  // both moduli free on the trusted part, where eqn (17b)'s cubic term is weak: the band of the
  // prediction keeps the control from showing a gap (without the band this seed shows one)
  EXPECT_FALSE(d.change.found) << d.change.onset << " " << d.change.delta_chi2;
}

// On a control, a candidate's parameter has nothing to fit: its fit must end on the stall bar
// (three iterations gaining < 0.1 sigma^2, the Gauss-Newton model promising < 1 sigma^2), not
// run to max_iterations along the valley it makes with the moduli (until session 9 the bar was
// compared in the wrong units and never fired: cantilever_compliance took 26 iterations here,
// 4 with the bar).
TEST(DiagnoseVerdict, CandidatesOnAControlStopOnTheStallBar) {
  const analysis::Diagnosis d = run(law_data({}));
  ASSERT_EQ(d.status, "ok") << d.reason;
  int fitted = 0;
  for (const analysis::CandidateResult& k : d.ranking) {
    if (k.status != "converged" && k.status != "not-converged") continue;
    ++fitted;
    EXPECT_LE(k.iterations, 10) << k.effect << ": " << k.reason;
  }
  EXPECT_GE(fitted, 3);
}

// The noise floor of 9c158f1 came from the 15 rows before contact alone and fell 35 % short on
// this seed (chi^2/dof 2.7: a false alarm); pooled with the contact rows it holds on every seed.
TEST(DiagnoseVerdict, ControlsOverSeedsRaiseAtMostOneAlarmInTen) {
  int alarms = 0;
  double worst = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const analysis::Diagnosis d = run(law_data({}, seed));
    alarms += d.verdict != "none";
    worst = std::max(worst, std::abs(d.noise_N / (0.02 * 8.0856e-9) - 1.0));
  }
  EXPECT_LE(alarms, 1);
}

TEST(DiagnoseNoise, PooledEstimateIsUnbiasedOnASmoothGap) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.1);
  double mean = 0;
  for (int rep = 0; rep < 200; ++rep) {
    std::vector<double> b, x, r;
    for (int i = 0; i < 15; ++i) b.push_back(g(rng));
    for (int i = 0; i < 60; ++i) {
      x.push_back(i * (1.0 + 0.3 * (i % 2))); // uneven spacing
      r.push_back(2.0 * std::sin(x.back() / 20.0) + g(rng));
    }
    mean += *analysis::pooled_noise(b, x, r).sigma / 200;
  }
  EXPECT_NEAR(mean, 0.1, 0.004);
  const analysis::NoiseEstimate few = analysis::pooled_noise({1.0}, {0.0, 1.0}, {0.0, 0.0});
  EXPECT_FALSE(few.sigma);
}

// The start scan (method step 6) on a sum of squares with its minimum at the third of seven
// values: it stops at the first value that fits clearly worse (the fourth), so the stronger
// ones, whose curves grind in a real solver, are never solved; a minimum at the last value, or
// values that cannot be had, do not stop it early.
TEST(DiagnoseScan, StopsAtTheFirstClearlyWorseValueAndNotBefore) {
  const std::vector<double> values{1, 2, 3, 4, 5, 6, 7};
  std::vector<double> asked;
  auto bowl = [&](double v) { asked.push_back(v); return 100.0 + 1e4 * (v - 3) * (v - 3); };
  analysis::ScanResult r = analysis::scan_weakest_first(values, bowl, 4.0, 100.0);
  EXPECT_EQ(r.best, 2u);
  EXPECT_DOUBLE_EQ(r.rss, 100.0);
  EXPECT_EQ(r.tried, 4u);
  EXPECT_EQ(asked.back(), 4.0);
  // a gentle rise (within 4x and 100 of the best) goes on
  r = analysis::scan_weakest_first(values, [](double v) { return 100.0 + 10 * (v - 3) * (v - 3); }, 4.0, 100.0);
  EXPECT_EQ(r.tried, 7u);
  EXPECT_EQ(r.best, 2u);
  // falling all the way: every value, the last the best
  r = analysis::scan_weakest_first(values, [](double v) { return 1000.0 / v; }, 4.0, 100.0);
  EXPECT_EQ(r.tried, 7u);
  EXPECT_EQ(r.best, 6u);
  // failures before any finite value do not stop it; one after the best does
  const double inf = std::numeric_limits<double>::infinity();
  r = analysis::scan_weakest_first(values, [&](double v) { return v < 3 ? inf : (v == 3 ? 50.0 : inf); }, 4.0, 100.0);
  EXPECT_EQ(r.best, 2u);
  EXPECT_EQ(r.tried, 4u);
}

TEST(DiagnoseNoise, LackOfFitIsUniformOnWhiteNoiseAndSmallOnATrend) {
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  int below = 0;
  for (int rep = 0; rep < 400; ++rep) {
    std::vector<double> x, r;
    for (int i = 0; i < 60; ++i) x.push_back(i), r.push_back(g(rng));
    below += analysis::lack_of_fit(x, r, 1.0).p < 0.05;
  }
  EXPECT_NEAR(below / 400.0, 0.05, 0.025); // p is uniform under white noise
  std::vector<double> x, r;
  for (int i = 0; i < 60; ++i) x.push_back(i), r.push_back(g(rng) + 1.2 * std::sin(i / 15.0)); // sum of trend^2 ~ 40
  const analysis::LackOfFit l = analysis::lack_of_fit(x, r, 1.0);
  EXPECT_TRUE(l.tested);
  EXPECT_LT(l.p, 1e-4);
  EXPECT_FALSE(analysis::lack_of_fit({0, 1, 2}, {0, 0, 0}, 1.0).tested);
}

/// A cantilever compliance of 40 % of the largest deformation at F_max, on eqn (17b) data.
model::MeasurementEffects hidden_compliance() {
  model::Case c = testcases::soft_shell();
  c.run.max_deformation = 320e-9;
  model::MeasurementEffects me;
  me.cantilever_stiffness = *law_17b(c).force_at(300e-9) / 120e-9;
  return me;
}

// With both moduli free, a compliance of even 60 % of the deformation is absorbed by them on a
// Reissner-plus-cubic curve (the base fit reaches the noise floor: F = a D + b D^3 is flexible
// enough); with the bending modulus known, 40 % is a gap, named and recovered (15 % is not:
// the likelihood ratio stays at 5.7, below the bar).
TEST(DiagnoseVerdict, CantileverComplianceIsNamedAndRecovered) {
  const model::MeasurementEffects me = hidden_compliance();
  const analysis::Diagnosis d = run(law_data(me), {}, {"area_dilatation_modulus"});
  ASSERT_EQ(d.status, "ok") << d.reason;
  EXPECT_EQ(d.verdict, "cantilever_compliance") << d.verdict_reason;
  const analysis::CandidateResult& top = d.ranking.front();
  ASSERT_EQ(top.effect, "cantilever_compliance");
  EXPECT_NEAR(top.parameters["cantilever_stiffness"]["value"].get<double>(), *me.cantilever_stiffness,
              0.2 * *me.cantilever_stiffness);
  EXPECT_LT(top.rms_after_N, 1.3 * d.noise_N);
  // The gap range starts at the onset read against the prediction's own uncertainty band
  // (137 nm here): there the base fit leaves 1.25 sigma rms and a 3.3 sigma largest residual,
  // the corrected fit 0.77 sigma.
  EXPECT_GT(top.rms_before_N, 1.5 * top.rms_after_N);
  EXPECT_GT(top.max_before_N, 3.0 * d.noise_N);
  EXPECT_TRUE(d.change.found);
  const analysis::Diagnosis both = run(law_data(me));
  EXPECT_EQ(both.verdict, "none") << both.verdict_reason;
  // ... and says so: the compliance is among what "none" does not exclude
  EXPECT_NE(std::find(both.absorbed_by_base.begin(), both.absorbed_by_base.end(), "cantilever_compliance"),
            both.absorbed_by_base.end());
}

TEST(DiagnoseVerdict, ForceBaselineIsNamed) {
  model::MeasurementEffects me;
  model::Case c = testcases::soft_shell();
  c.run.max_deformation = 320e-9;
  const double fmax = *law_17b(c).force_at(300e-9);
  me.force_offset = 0.06 * fmax;
  const analysis::Diagnosis d = run(law_data(me));
  EXPECT_EQ(d.verdict, "force_baseline") << d.verdict_reason;
}

TEST(DiagnoseVerdict, WithTheTrueEffectLeftOutItIsNotAConfidentWrongEffect) {
  const model::MeasurementEffects me = hidden_compliance();
  const analysis::Diagnosis d = run(law_data(me), {"cantilever_compliance"}, {"area_dilatation_modulus"});
  EXPECT_EQ(d.verdict, "unexplained") << d.verdict_reason;
}

// The leave-one-out verdicts a single run reports are those of runs with --exclude: the
// candidates' fits do not depend on each other. Refitting them on two threads changes nothing.
TEST(DiagnoseVerdict, LeaveOneOutOfOneRunIsTheRunWithTheEffectExcluded) {
  const model::MeasurementEffects me = hidden_compliance();
  const analysis::Diagnosis d = run(law_data(me), {}, {"area_dilatation_modulus"}, 2);
  ASSERT_EQ(d.verdict, "cantilever_compliance") << d.verdict_reason;
  const analysis::Diagnosis one = run(law_data(me), {}, {"area_dilatation_modulus"}, 1);
  ASSERT_EQ(one.ranking.size(), d.ranking.size());
  for (std::size_t i = 0; i < d.ranking.size(); ++i) {
    EXPECT_EQ(one.ranking[i].effect, d.ranking[i].effect);
    EXPECT_EQ(one.ranking[i].delta_aic, d.ranking[i].delta_aic);
  }
  ASSERT_GE(d.leave_one_out.size(), 3u);
  for (const auto& [effect, verdict] : d.leave_one_out) {
    const analysis::Diagnosis ex = run(law_data(me), {effect}, {"area_dilatation_modulus"});
    EXPECT_EQ(verdict, ex.verdict) << effect << " left out";
  }
}

TEST(DiagnoseVerdict, BadTrustedFractionIsInvalidArgument) {
  analysis::DiagnoseOptions o;
  o.trusted_fraction = 1.5;
  o.source.simulate = law_17b;
  EXPECT_THROW(analysis::diagnose(law_data({}), testcases::soft_shell(), o), std::invalid_argument);
}

} // namespace
} // namespace afm
