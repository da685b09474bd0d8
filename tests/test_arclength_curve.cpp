// Pseudo-arclength continuation of the contact branch ([run] continuation = "arclength",
// `afmshell curve --continuation arclength`; docs/formulation.md section 9):
//  - without a fold it gives the natural (pole-height) curve: F at the same cantilever position
//    to 1e-6 of F_max, the same buckling point within a step;
//  - on a thin shell with a fold in z_cs at buckling (h = 5 nm, R0 = 2 um, liquid inside, thin
//    film; found by sweeping thin shells from teaching_pogorelov.toml) natural steps in z_cs
//    jump to the post-buckling branch, while the arclength branch goes round the fold, with
//    no jump, and reports its two limit points, the first where the pole-height continuation
//    reports it;
//  - off a zero-force state whose pole the adhesion has already dimpled (a thin shell on the
//    Definity films, kb^ = 1.2e-5) the first arclength step's secant (the chord of the first
//    pole-height step) fails at every halving; the retry along the tangent at that point passes
//    it and the curve reaches its buckling point (without the retry it stopped after 2 points:
//    the 30 x 30 regime map of docs/sweeps.md);
//  - an arclength step that can still be halved is solved as a trial (path::Control::trial): a
//    failed trial costs the first strategy's iterations, not the fallbacks'; on a thin shell
//    whose fold the steps approach by halving (kb^ = 4.06e-5 on the Definity films) the curve
//    is the same point for point, with far fewer Jacobian passes;
//  - the case key and the option reach metadata.json; bad values exit with code 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <nlohmann/json.hpp>

#include "io/case_file.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "shooting/multiple_shooting.hpp"
#include "problems/cli.hpp"
#include "problems/run_curve.hpp"

using namespace afm;

namespace {

using Run = testcases::Traced;

std::unique_ptr<Run> trace(const model::Case& c, int points, path::Continuation kind) {
  shooting::ShootingSettings s;
  s.integrator = "odeint";
  s.rtol = 1e-8;
  return testcases::trace(c, points, s, kind);
}

double f_max(const path::ForceCurve& c) {
  double f = 0;
  for (const auto& p : c.points) f = std::max(f, p.obs.force);
  return f;
}

/// Largest |F_arclength - F_natural| / F_max over the arclength points, F_natural solved at
/// each arclength point's z_cs from the natural point nearest in Delta_C.
double worst_force_mismatch(Run& nat, const Run& arc) {
  const double fm = f_max(nat.curve);
  double worst = 0;
  for (const auto& p : arc.curve.points) {
    const auto* best = &nat.curve.points.front();
    for (const auto& q : nat.curve.points)
      if (std::abs(q.delta_c - p.delta_c) < std::abs(best->delta_c - p.delta_c)) best = &q;
    Eigen::VectorXd u = best->u;
    const auto sum = nat.solver->solve({path::ControlKind::CantileverPosition, p.obs.z_cs}, u);
    EXPECT_TRUE(sum.ok) << "no natural solve at Delta_C^ = " << p.delta_c << ": " << sum.message;
    if (!sum.ok) continue;
    worst = std::max(worst, std::abs(nat.solver->observe(u).force - p.obs.force) / fm);
  }
  return worst;
}

/// The thin shell with a fold in z_cs at buckling (the sweep's h5_dA2_W5e-07_liquid, to 40 nm).
model::Case fold_case() {
  return io::parse_case(R"(
[case]
name = "fold_thin_liquid"
[shell]
radius = "2 um"
law = "neo-hookean"
youngs_modulus = "1 GPa"
thickness = "5 nm"
poisson_ratio = 0.5
surface_tension = "0 N/m"
[fluid]
kind = "liquid"
ambient_pressure = "101325 Pa"
[cantilever]
shape = "flat"
potential = "attractive-repulsive"
w0 = "2.5e-6 N/m"
delta_a = "2 nm"
[run]
max_deformation = "40 nm"
points = 27
continuation = "arclength"
)",
                        "fold_thin_liquid.toml");
}

} // namespace

TEST(ArclengthCurve, NoFoldPogorelovSameCurveAndBuckling) {
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/teaching_pogorelov.toml");
  auto nat = trace(c, 40, path::Continuation::Natural);
  auto arc = trace(c, 40, path::Continuation::Arclength);
  ASSERT_TRUE(nat->curve.complete) << nat->curve.reason;
  ASSERT_TRUE(arc->curve.complete) << arc->curve.reason;
  EXPECT_TRUE(nat->curve.limit_points.empty());
  EXPECT_TRUE(arc->curve.limit_points.empty());
  const double L = nat->model.scales.length;
  const double worst = worst_force_mismatch(*nat, *arc);
  std::printf("Pogorelov, no fold: %zu natural / %zu arclength points; max |F_arc - F_nat| / F_max = %.2e\n",
              nat->curve.points.size(), arc->curve.points.size(), worst);
  EXPECT_LT(worst, 1e-6);
  // the same end point (both solve exactly at max_deformation)
  EXPECT_NEAR(arc->curve.points.back().obs.force, nat->curve.points.back().obs.force, 1e-6 * f_max(nat->curve));
  ASSERT_TRUE(nat->curve.buckling.found);
  ASSERT_TRUE(arc->curve.buckling.found);
  std::printf("buckling: natural %.2f nm, arclength %.2f nm (step %.2f nm)\n", nat->curve.buckling.delta_c * L * 1e9,
              arc->curve.buckling.delta_c * L * 1e9, nat->step * L * 1e9);
  EXPECT_LE(std::abs(nat->curve.buckling.delta_c - arc->curve.buckling.delta_c), nat->step);
}

TEST(ArclengthCurve, NoFoldDefinitySameCurve) {
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  auto nat = trace(c, 15, path::Continuation::Natural);
  auto arc = trace(c, 15, path::Continuation::Arclength);
  ASSERT_TRUE(nat->curve.complete) << nat->curve.reason;
  ASSERT_TRUE(arc->curve.complete) << arc->curve.reason;
  const double worst = worst_force_mismatch(*nat, *arc);
  std::printf("Definity, no fold: max |F_arc - F_nat| / F_max = %.2e\n", worst);
  EXPECT_LT(worst, 1e-6);
  EXPECT_TRUE(arc->curve.limit_points.empty());
  EXPECT_EQ(nat->curve.buckling.found, arc->curve.buckling.found);
}

TEST(ArclengthCurve, ThinShellFoldPassedByArclengthNotByZcsSteps) {
  const model::Case c = fold_case();
  ASSERT_EQ(c.run.continuation, model::ContinuationKind::Arclength);
  const int points = c.run.points;
  auto nat = trace(c, points, path::Continuation::Natural); // north-pole height as control
  auto arc = trace(c, points, path::Continuation::Arclength);
  ASSERT_TRUE(nat->curve.complete) << nat->curve.reason;
  ASSERT_TRUE(arc->curve.complete) << arc->curve.reason;
  const double L = nat->model.scales.length, Fs = nat->model.scales.force(), step = nat->step;

  // (c) the pole-height continuation passes the fold too and reports its first limit point
  ASSERT_FALSE(nat->curve.limit_points.empty());
  ASSERT_GE(arc->curve.limit_points.size(), 2u);
  const double lp_nat = nat->curve.limit_points[0], lp_up = arc->curve.limit_points[0],
               lp_down = arc->curve.limit_points[1];
  std::printf("limit points: pole-height natural %.3f nm; arclength %.3f nm (largest Delta_C) and %.3f nm "
              "(smallest), step %.3f nm\n",
              lp_nat * L * 1e9, lp_up * L * 1e9, lp_down * L * 1e9, step * L * 1e9);
  EXPECT_LE(std::abs(lp_up - lp_nat), step);
  EXPECT_LT(lp_down, lp_up);              // the fold: Delta_C goes back between them
  EXPECT_GT(lp_up - lp_down, 0.05 * step); // and not by a rounding error

  // (a) natural steps in z_cs alone, from the zero-force point on, each from the last two
  //     solutions (secant predictor): at the fold the solution jumps to the post-buckling
  //     branch (F falls, the pole gap leaps) or the solve fails.
  auto& solver = *arc->solver;
  const double z0 = nat->curve.z_cs_zero;
  std::vector<Eigen::VectorXd> us{nat->curve.points.front().u};
  std::vector<path::Observables> obs{nat->curve.points.front().obs};
  bool failed = false;
  for (int k = 1; k <= points - 1; ++k) {
    const double z = z0 - k * step;
    Eigen::VectorXd u = us.back();
    if (us.size() > 1) u += us.back() - us[us.size() - 2];
    if (!solver.solve({path::ControlKind::CantileverPosition, z}, u).ok) { failed = true; break; }
    us.push_back(u);
    obs.push_back(solver.observe(u));
  }
  // The jump: the first step whose pole-gap change exceeds ten times every earlier one.
  int jump = -1;
  double max_dgap_before = 0;
  for (size_t k = 0; k + 1 < obs.size(); ++k) {
    const double dg = std::abs(obs[k + 1].pole_gap - obs[k].pole_gap);
    if (k >= 2 && dg > 10.0 * max_dgap_before) { jump = static_cast<int>(k); break; }
    max_dgap_before = std::max(max_dgap_before, dg);
  }
  ASSERT_TRUE(failed || jump >= 1) << "z_cs steps passed the fold without a jump";
  double gap_leap = 0;
  if (jump >= 1) {
    const double d_before = jump * step, d_after = (jump + 1) * step;
    gap_leap = obs[jump + 1].pole_gap - obs[jump].pole_gap;
    const double slope_before = (obs[jump].force - obs[jump - 1].force) / step;
    const double slope_jump = (obs[jump + 1].force - obs[jump].force) / step;
    double f_fold = 0; // the arclength curve's force at its first limit point (largest Delta_C)
    for (const auto& p : arc->curve.points)
      if (std::abs(p.delta_c - lp_up) < 0.1 * step) f_fold = std::max(f_fold, p.obs.force);
    std::printf("z_cs steps: jump between Delta_C = %.2f and %.2f nm: F %.4g -> %.4g nN (slope %.3g -> %.3g nN/nm), "
                "pole gap %.2f -> %.2f nm (earlier changes <= %.3f nm); F at the fold %.4g nN never reached\n",
                d_before * L * 1e9, d_after * L * 1e9, obs[jump].force * Fs * 1e9, obs[jump + 1].force * Fs * 1e9,
                slope_before * Fs / L, slope_jump * Fs / L, obs[jump].pole_gap * L * 1e9,
                obs[jump + 1].pole_gap * L * 1e9, max_dgap_before * L * 1e9, f_fold * Fs * 1e9);
    // at the fold: the last z_cs point before the limit point, the next one beyond it
    EXPECT_LE(d_before, lp_up);
    EXPECT_GE(d_after, lp_up);
    EXPECT_GT(gap_leap, 0.0);                    // onto the dimpled branch
    EXPECT_LT(slope_jump, 0.3 * slope_before);   // and a kink in F
    EXPECT_GT(f_fold, obs[jump + 1].force);      // the force at the fold is skipped
  }

  // (b) the arclength branch has no such jump: it goes round the fold through the states the
  //     z_cs steps skipped (pole gaps inside their leap), with the pole gap growing steadily,
  //     and comes back (Delta_C decreasing) between the two limit points.
  const auto& P = arc->curve.points;
  int going_back = 0, inside_leap = 0, gap_falls = 0;
  for (size_t i = 1; i < P.size(); ++i) {
    if (P[i].delta_c < P[i - 1].delta_c) ++going_back;
    if (P[i].obs.pole_gap < P[i - 1].obs.pole_gap - 1e-3 * gap_leap && P[i].delta_c > 0.5 * lp_up) ++gap_falls;
  }
  if (jump >= 1)
    for (const auto& p : P)
      if (p.obs.pole_gap > obs[jump].pole_gap && p.obs.pole_gap < obs[jump + 1].pole_gap) ++inside_leap;
  std::printf("arclength: %zu points, %d with Delta_C decreasing, %d inside the z_cs steps' pole-gap leap\n",
              P.size(), going_back, inside_leap);
  EXPECT_GE(going_back, 1);
  EXPECT_EQ(gap_falls, 0);
  if (jump >= 1) EXPECT_GE(inside_leap, 3);
  // after the fold both continuations are on the same branch: the same F at max_deformation
  EXPECT_NEAR(P.back().obs.force, nat->curve.points.back().obs.force, 1e-6 * f_max(nat->curve));
}

// ---------------------------------------------------------------------------------------
// Case key and command line

namespace {
std::string tmpdir() { return afm::testcases::scratch_dir("arc"); }
using afm::testcases::slurp;
int run(const std::string& args, std::string& out) { return afm::testcases::run_afmshell(args, tmpdir(), out); }
const char* kCase = R"([shell]
radius = "2.1 um"
law = "neo-hookean"
area_dilatation_modulus = "0.19 N/m"
bending_modulus = "5.8e-16 N*m"
[cantilever]
potential = "attractive-repulsive"
w0 = "1e-4 N/m"
delta_a = "50 nm"
[run]
max_deformation = "20 nm"
points = 5
integrator = "odeint"
)";
} // namespace

namespace {
/// A thinner shell on the Definity films (cases/definity_fig7.toml with this bending modulus
/// [N m] and ambient pressure [Pa]), to 500 nm: a point of the regime map (docs/sweeps.md).
model::Case thin_definity(double bending_modulus, double ambient_pressure) {
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  c.shell.bending_modulus = bending_modulus;
  c.fluid.ambient_pressure = ambient_pressure;
  c.run.max_deformation = 500e-9;
  return c;
}

/// Its arclength curve as the regime map traces it: 10 points (a 55 nm first step), odeint at
/// 1e-8, ended at buckling; `jacobians`, where given, gets the solver's Jacobian passes.
path::ForceCurve trace_to_buckling(const model::Case& c, const path::ContinuationPolicy& policy = {},
                                   int* jacobians = nullptr) {
  const model::Model m = model::make_model(c);
  shooting::ShootingSettings s;
  s.integrator = "odeint";
  s.rtol = 1e-8;
  s.max_pole_deformation = 0.5 * c.run.max_deformation / c.shell.radius;
  shooting::ShootingSolver solver(m, s);
  path::PathSettings ps;
  ps.max_deformation = c.run.max_deformation / c.shell.radius;
  ps.points = 10;
  ps.continuation = path::Continuation::Arclength;
  ps.stop_at_buckling = true;
  ps.policy = policy;
  path::ForceCurve curve = path::trace_curve(solver, m, ps);
  if (jacobians) *jacobians = solver.work().jacobians;
  return curve;
}
} // namespace

TEST(ArclengthCurve, OffAnAdhesionDimpledPoleTheTangentRetryReachesBuckling) {
  // kb^ = 1.22e-5, PA^ = 1e-3 (Definity: 5.8e-16 N m): the first step's chord from the
  // zero-force point cuts the bend
  const model::Case c = thin_definity(1.0216e-17, 90.476);
  const model::Model m = model::make_model(c);
  const path::ForceCurve curve = trace_to_buckling(c);
  ASSERT_GE(curve.points.size(), 4u) << curve.reason;
  EXPECT_LT(curve.points.front().obs.pole_curvature, 0.0) << "the premise: the pole is dimpled at F = 0";
  EXPECT_TRUE(curve.complete) << curve.reason;
  ASSERT_TRUE(curve.buckling.found) << curve.reason;
  for (size_t i = 1; i < 4; ++i) EXPECT_GT(curve.points[i].delta_c, curve.points[i - 1].delta_c) << "point " << i;
  // Eqn (15), Delta_C = 5 h for nu = 0.5 (h = 3 sqrt(kb^) R0): 110 nm here; the wide adhesive
  // film (deltaA / R0 = 0.024) lets this shell buckle earlier (78.9 nm when this was written).
  const double eqn15 = 15.0 * std::sqrt(m.groups.kb_hat);
  std::printf("kb^ %.3g: buckling at Delta_C^ %.5f (eqn 15: %.5f), %zu points, %d solves\n", m.groups.kb_hat,
              curve.buckling.delta_c, eqn15, curve.points.size(), curve.solves);
  EXPECT_GT(curve.buckling.delta_c, 0.5 * eqn15);
  EXPECT_LT(curve.buckling.delta_c, 1.0 * eqn15);
}

// A trial (Control::trial) gives up after modified and full Newton steps: no line search, no
// accurate mode, no solve again from the last point. From a guess Newton cannot correct, both
// fail, the trial within the first strategy's iteration budget and the full solve beyond it.
TEST(ArclengthCurve, AFailedTrialSolveCostsOnlyTheFirstStrategy) {
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  const model::Model m = model::make_model(c);
  shooting::ShootingSettings s;
  s.integrator = "odeint";
  shooting::ShootingSolver solver(m, s);
  path::Control c0{path::ControlKind::PoleGap, 0.5};
  Eigen::VectorXd u = solver.sphere_guess(c0);
  ASSERT_TRUE(solver.solve(c0, u).ok);
  // An arclength hyperplane through a point far off the branch (the solution stretched by 40 %).
  path::Control far;
  far.kind = path::ControlKind::Arclength;
  far.origin = 1.4 * u;
  far.direction = Eigen::VectorXd::Ones(u.size());
  const shooting::NewtonSettings& ns = s.newton;
  Eigen::VectorXd ut = far.origin, uf = far.origin;
  far.trial = true;
  const path::SolveSummary trial = solver.solve(far, ut);
  far.trial = false;
  const path::SolveSummary full = solver.solve(far, uf);
  std::printf("far guess: trial %s after %d iterations, full solve %s after %d\n", trial.ok ? "ok" : "failed",
              trial.iterations, full.ok ? "ok" : "failed", full.iterations);
  ASSERT_FALSE(trial.ok) << "the premise: a guess Newton cannot correct";
  EXPECT_LE(trial.iterations, ns.reuse_iterations + ns.full_step_iterations);
  if (!full.ok) EXPECT_GT(full.iterations, ns.reuse_iterations + ns.full_step_iterations);
}

// The fold of a thin shell approached by halved arclength steps: kb^ = 4.06e-5, PA^ = 0.0158 on
// the Definity films, 10 points to 500 nm, ended at buckling (a point of the 30 x 30 regime map,
// where 8 steps failed before a halving passed). With trial solves the failed steps end early,
// every accepted step is the same, so the curve is the same point for point.
TEST(ArclengthCurve, TrialSolvesGiveTheSameFoldCurveForFewerJacobianPasses) {
  const model::Case c = thin_definity(3.39828e-17, 1430.677); // kb^ = 4.06e-5, PA^ = 0.0158
  struct Traced {
    path::ForceCurve curve;
    int jacobians = 0;
  };
  auto trace = [&](bool trials) {
    path::ContinuationPolicy policy;
    policy.arclength_trial_solves = trials;
    Traced t;
    t.curve = trace_to_buckling(c, policy, &t.jacobians);
    return t;
  };
  const Traced with = trace(true), without = trace(false);
  std::printf("fold curve: %zu / %zu points, %d / %d failed solves, %d / %d Jacobian passes (trials / none); "
              "buckling at Delta_C^ %.6f / %.6f\n",
              with.curve.points.size(), without.curve.points.size(), with.curve.failed_solves,
              without.curve.failed_solves, with.jacobians, without.jacobians, with.curve.buckling.delta_c,
              without.curve.buckling.delta_c);
  ASSERT_TRUE(with.curve.complete) << with.curve.reason;
  ASSERT_TRUE(without.curve.complete) << without.curve.reason;
  ASSERT_TRUE(with.curve.buckling.found);
  ASSERT_FALSE(with.curve.limit_points.empty()) << "the premise: a fold in Delta_C before the dimple";
  EXPECT_GE(without.curve.failed_solves, 4) << "the premise: steps into the fold fail before a halving passes";
  ASSERT_EQ(with.curve.points.size(), without.curve.points.size());
  double worst = 0.0, fmax = 0.0;
  for (size_t i = 0; i < with.curve.points.size(); ++i) {
    EXPECT_NEAR(with.curve.points[i].delta_c, without.curve.points[i].delta_c, 1e-9) << "point " << i;
    worst = std::max(worst, std::abs(with.curve.points[i].obs.force - without.curve.points[i].obs.force));
    fmax = std::max(fmax, std::abs(without.curve.points[i].obs.force));
  }
  EXPECT_LT(worst, 1e-7 * fmax);
  EXPECT_NEAR(with.curve.buckling.delta_c, without.curve.buckling.delta_c, 1e-9);
  EXPECT_NEAR(with.curve.limit_points.front(), without.curve.limit_points.front(), 1e-9);
  EXPECT_LT(2 * with.jacobians, without.jacobians) << "a failed trial costs its first strategy only";
}

TEST(ArclengthCurve, CaseKeyAndOptionReachMetadataBadValuesExit2) {
  const std::string dir = tmpdir();
  const std::string good = dir + "/good.toml", bad = dir + "/bad.toml";
  std::ofstream(good) << kCase << "continuation = \"arclength\"\n";
  std::ofstream(bad) << kCase << "continuation = \"arclenght\"\n";
  std::string out;
  ASSERT_EQ(run("curve " + good + " --no-plot -q --out " + dir + "/a", out), 0) << out;
  auto meta = nlohmann::json::parse(slurp(dir + "/a/metadata.json"));
  EXPECT_EQ(meta["case"]["run"]["continuation"], "arclength");
  EXPECT_TRUE(meta["limit_points_delta_c_m"].is_array());
  // the option overrides the case
  ASSERT_EQ(run("curve " + good + " --continuation natural --no-plot -q --out " + dir + "/n", out), 0) << out;
  meta = nlohmann::json::parse(slurp(dir + "/n/metadata.json"));
  EXPECT_EQ(meta["case"]["run"]["continuation"], "natural");
  // bad values: exit code 2, the key, the value and what is allowed
  EXPECT_EQ(run("curve " + bad + " --no-plot -q --out " + dir + "/b", out), 2);
  EXPECT_NE(out.find("continuation = \"arclenght\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"natural\" or \"arclength\""), std::string::npos) << out;
  EXPECT_NE(out.find("did you mean \"arclength\""), std::string::npos) << out;
  EXPECT_EQ(run("curve " + good + " --continuation pseudo --no-plot -q --out " + dir + "/c", out), 2);
  EXPECT_NE(out.find("--continuation pseudo"), std::string::npos) << out;
  EXPECT_NE(out.find("natural, arclength"), std::string::npos) << out;
}
