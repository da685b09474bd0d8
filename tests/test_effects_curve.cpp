// The physical effects along whole curves (issue 12, "what it must show"; docs/effects.md):
//  - every effect at its off value gives today's curve (to 1e-12 of F_max);
//  - plastic bending: m_p -> infinity is elastic; before the first buckle the plastic curve is
//    the elastic one within 1 %, after it the force is lower and the curve flatter;
//  - prestretch 1 + e: the Laplace tension T = P_over R / 2 at zero force, a stiffer Reissner
//    slope that rises with e;
//  - drainage: c -> 0 is the constant-volume curve, c large the constant-pressure one;
//  - shooting and FEM (`afmshell crosscheck`) agree to 0.5 % of F_max with each effect on, on
//    the teaching cases: a lipid with prestretch, a polymer through buckling with yield, a
//    capsule with drainage; and the energy stays consistent, F = -dU_T/dz_cs, with each: the
//    finite-difference residual of a coarse curve (O(step^2)) no larger than without the effect.
// Short curves with the Odeint integrator keep the file at ~30 s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "io/case_file.hpp"
#include "model/measurement_effects.hpp"
#include "sim/simulate.hpp"
#include "problems/cases.hpp"
#include "problems/cli.hpp"
#include "problems/run_curve.hpp"

using namespace afm;

namespace {

model::Case shortened(const std::string& stem, double max_def) {
  model::Case c = testcases::repo_case(stem);
  c.run.max_deformation = max_def;
  c.run.integrator = "odeint";
  c.effects = {}; // the teaching cases of effects carry theirs; the base curve has none
  return c;
}

std::unique_ptr<testcases::Traced> traced(const model::Case& c, int points) {
  auto t = testcases::trace(c, points, 1e-8, 0, "odeint");
  EXPECT_TRUE(t->curve.complete) << c.name << ": " << t->curve.reason;
  return t;
}

double max_force(const path::ForceCurve& c) {
  double f = 0;
  for (const auto& p : c.points) f = std::max(f, std::abs(p.obs.force));
  return f;
}

/// F of `b` at the Delta_C of each point of `a` (interpolated), largest |difference| / F_max(a).
double max_difference(const path::ForceCurve& a, const path::ForceCurve& b) {
  double worst = 0;
  const double top = std::min(a.points.back().delta_c, b.points.back().delta_c);
  for (const auto& p : a.points) {
    if (p.delta_c > top) continue;
    worst = std::max(worst, std::abs(testcases::force_at(b, p.delta_c) - p.obs.force));
  }
  return worst / max_force(a);
}

/// Largest |-dU_T/dz_cs - F| / F_max between neighbouring points.
double energy_inconsistency(const path::ForceCurve& c) {
  double worst = 0;
  const auto& pts = c.points;
  for (size_t i = 1; i < pts.size(); ++i) {
    const double dz = pts[i].obs.z_cs - pts[i - 1].obs.z_cs;
    if (std::abs(dz) < 1e-9) continue;
    const double dU = pts[i].obs.total_energy() - pts[i - 1].obs.total_energy();
    worst = std::max(worst, std::abs(-dU / dz - 0.5 * (pts[i].obs.force + pts[i - 1].obs.force)));
  }
  return worst / max_force(c);
}

} // namespace

namespace {
std::string case_text(const std::string& stem) {
  std::ifstream in(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `text` without the lines that start with `key` (the key then takes its default).
std::string without(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) != 0) out += line + "\n";
  return out;
}

sim::SimulatedCurve simulated(const std::string& text, const std::string& name, double max_def, int points) {
  model::Case c = io::parse_case(text, name);
  c.run.max_deformation = max_def;
  c.run.points = points;
  c.run.integrator = "odeint";
  sim::SimulatedCurve s = sim::simulate(c);
  EXPECT_TRUE(s.complete) << name << ": " << s.reason;
  model::apply_measurement(c.effects.measurement, s.delta_c_m, s.force_N); // as `afmshell curve` reports it
  return s;
}
} // namespace

TEST(EffectsCurve, OffValuesGiveTodaysCurve) {
  // Each case twice through the case file: as today's model (no [effects]; the gas without
  // polytropic_exponent, so at the default), and with every [effects] key that applies written
  // at its off value (the gas exponent at its nominal 1.07; cantilever_stiffness is off when
  // absent, so it is written huge, k_c = 1e30 N/m, which moves Delta by F / k_c ~ 1e-38 m).
  // The yield keys are off only when absent (the base); the limit m_p -> inf is
  // PlasticBendingChangesNothingBeforeTheBuckleAndFlattensAfter's (1e-7: the plastic branch is
  // another arithmetic path, 3e-10 of F_max here at sigma_y = 1e15 Pa). Forces point by point.
  const std::string measurement_off = "contact = \"frictionless\"\ncontact_offset = \"0 nm\"\n"
                                      "force_offset = \"0 N\"\nforce_tilt = \"0 N/m\"\nsensitivity_scale = 1\n"
                                      "cantilever_stiffness = \"1e30 N/m\"\n";
  struct Pair { std::string stem, base, off; double max_def; int points; };
  const std::string definity = case_text("definity_fig7");       // gas at 1.07, lipid form
  const std::string cubic = case_text("teaching_cubic");         // liquid, polymer form
  const std::string pogorelov = case_text("teaching_pogorelov"); // polymer, through buckling
  ASSERT_NE(definity.find("polytropic_exponent = 1.07"), std::string::npos);
  const std::vector<Pair> pairs = {
      {"definity_fig7", without(definity, "polytropic_exponent"),
       definity + "\n[effects]\nprestretch = 1\n" + measurement_off, 150e-9, 10},
      {"teaching_cubic", cubic,
       cubic + "\n[effects]\nprestretch = 1\ndrainage_compliance = \"0 m^3/Pa\"\n" +
           measurement_off,
       500e-9, 10},
      {"teaching_pogorelov", pogorelov,
       pogorelov + "\n[effects]\nprestretch = 1\n" + measurement_off, 140e-9, 16},
  };
  for (const Pair& p : pairs) {
    SCOPED_TRACE(p.stem);
    ASSERT_EQ(p.base.find("[effects]"), std::string::npos);
    const auto a = simulated(p.base, p.stem + ".toml", p.max_def, p.points);
    const auto b = simulated(p.off, p.stem + "_off.toml", p.max_def, p.points);
    ASSERT_GE(a.force_N.size(), 5u);
    ASSERT_EQ(a.force_N.size(), b.force_N.size());
    EXPECT_EQ(a.buckling_delta_c_m.has_value(), b.buckling_delta_c_m.has_value());
    double f_max = 0, d_max = 0, df = 0, dd = 0;
    for (size_t i = 0; i < a.force_N.size(); ++i) {
      f_max = std::max(f_max, std::abs(a.force_N[i]));
      d_max = std::max(d_max, std::abs(a.delta_c_m[i]));
      df = std::max(df, std::abs(a.force_N[i] - b.force_N[i]));
      dd = std::max(dd, std::abs(a.delta_c_m[i] - b.delta_c_m[i]));
    }
    std::printf("%s: off values move F by %.2e of F_max, Delta by %.2e of its largest\n", p.stem.c_str(), df / f_max,
                dd / d_max);
    EXPECT_LE(df, 1e-12 * f_max);
    EXPECT_LE(dd, 1e-12 * d_max);
  }
}

TEST(EffectsCurve, PlasticBendingChangesNothingBeforeTheBuckleAndFlattensAfter) {
  // teaching_pogorelov: E = 1 GPa, h = 20 nm, R0 = 2 um; elastic buckling at Delta_C ~ 100 nm.
  const model::Case elastic = shortened("teaching_pogorelov", 200e-9);
  auto e = traced(elastic, 40);
  ASSERT_TRUE(e->curve.buckling.found);
  const double buckle = e->curve.buckling.delta_c;

  model::Case huge = elastic; // m_p a million times the moment of a flattened pole
  huge.effects.yield_stress = 1e6 * 1e9;
  auto h = traced(huge, 40);
  EXPECT_LT(max_difference(e->curve, h->curve), 1e-7); // the solver's tolerance

  model::Case yielding = elastic;
  yielding.effects.yield_stress = 20e6; // 2 % of E
  auto p = traced(yielding, 40);
  const double e_el = energy_inconsistency(e->curve), e_pl = energy_inconsistency(p->curve);
  std::printf("energy consistency: elastic %.2e, plastic %.2e of F_max\n", e_el, e_pl);
  EXPECT_LT(e_pl, 1.5 * e_el + 2e-4);
  double before = 0;
  for (const auto& q : e->curve.points)
    if (q.delta_c <= 0.7 * buckle && q.obs.force > 0.05 * max_force(e->curve))
      before = std::max(before, std::abs(testcases::force_at(p->curve, q.delta_c) / q.obs.force - 1.0));
  std::printf("plastic (20 MPa): largest relative change before 0.7 x buckling: %.3g\n", before);
  EXPECT_LT(before, 0.01);
  // after the buckle: lower, and flatter over the last 30 % of the curve
  const double end = e->curve.points.back().delta_c, from = 0.7 * end;
  for (const auto& q : e->curve.points)
    if (q.delta_c >= buckle + 0.2 * (end - buckle)) EXPECT_LT(testcases::force_at(p->curve, q.delta_c), 0.97 * q.obs.force);
  const auto slope = [&](const path::ForceCurve& c) {
    return (testcases::force_at(c, end) - testcases::force_at(c, from)) / (end - from);
  };
  std::printf("post-buckling slope: elastic %.4g, plastic %.4g (chi units)\n", slope(e->curve), slope(p->curve));
  EXPECT_LT(slope(p->curve), 0.95 * slope(e->curve));
}

TEST(EffectsCurve, PrestretchGivesLaplaceAtZeroForceAndAStifferReissnerSlope) {
  {
    model::Case c = shortened("definity_fig7", 60e-9);
    c.effects.prestretch = 1.005;
    auto t = traced(c, 6);
    const auto& zero = t->curve.points.front();
    EXPECT_NEAR(zero.delta_c, 0.0, 1e-12);
    const path::Profile pr = t->solver->profile(zero.u);
    size_t eq = 0;
    for (size_t i = 0; i < pr.s0.size(); ++i)
      if (std::abs(pr.s0[i] - M_PI / 2) < std::abs(pr.s0[eq] - M_PI / 2)) eq = i;
    const double T = pr.tau_s[eq], P = zero.obs.overpressure, R = pr.r[eq];
    const double T0 = t->model.unloaded_tension();
    std::printf("prestretch 1.005: T = %.6g, P_over R / 2 = %.6g, unloaded tension %.6g (chi units)\n", T, P * R / 2, T0);
    EXPECT_NEAR(T, P * R / 2, 1e-4 * T);   // Laplace at the equator, zero force (to the root's tolerance)
    EXPECT_NEAR(T, T0, 1e-2 * T0);         // the film barely loads the zero-force shell
  }
  // Reissner regime (teaching_reissner): the slope rises with the pre-tension
  double previous = 0, e_base = 0;
  for (double e : {0.0, 1e-3, 3e-3}) {
    model::Case c = shortened("teaching_reissner", 60e-9);
    c.effects.prestretch = 1.0 + e;
    auto t = traced(c, 12);
    const auto& pts = t->curve.points;
    const double k = (testcases::force_at(t->curve, pts.back().delta_c) -
                      testcases::force_at(t->curve, 0.3 * pts.back().delta_c)) / (0.7 * pts.back().delta_c);
    std::printf("prestretch %.4f: slope %.5g (chi units)\n", 1.0 + e, k);
    if (e > 0) EXPECT_GT(k, 1.05 * previous) << e;
    if (e == 0) e_base = energy_inconsistency(t->curve);
    else EXPECT_LT(energy_inconsistency(t->curve), 1.5 * e_base + 2e-4) << e;
    previous = k;
  }
}

TEST(EffectsCurve, DrainageBetweenConstantVolumeAndConstantPressure) {
  // teaching_cubic to 300 nm (the soft shell without a pressure to hold it stops near 480 nm):
  // R0 = 3 um, chi = 0.03 N/m, the shell's own volume compliance pi R0^4 / chi = 8.5e-21 m^3/Pa.
  // Forces compared at the last point, solved at exactly Delta_C = 300 nm.
  const model::Case liquid = shortened("teaching_cubic", 300e-9);
  const double c_ref = M_PI * std::pow(3e-6, 4) / 0.03;
  model::Case isobaric = liquid;
  isobaric.fluid.kind = model::FluidKind::Gas;
  isobaric.fluid.polytropic_exponent = 0.0;
  auto v = traced(liquid, 12), g = traced(isobaric, 12);
  const double Fv = v->curve.points.back().obs.force, Fg = g->curve.points.back().obs.force;
  const double e_base = energy_inconsistency(v->curve);
  EXPECT_GT(Fv, 1.5 * Fg); // the two limits are far apart: the test can tell them
  auto with = [&](double c) {
    model::Case d = liquid;
    d.effects.drainage_compliance = c * c_ref;
    auto t = traced(d, 12);
    const double F = t->curve.points.back().obs.force;
    std::printf("drainage c = %.0e c_ref: F / F_constant_volume - 1 = %.2e, F / F_constant_pressure - 1 = %.2e, "
                "energy consistency %.2e (without drainage %.2e)\n",
                c, F / Fv - 1, F / Fg - 1, energy_inconsistency(t->curve), e_base);
    EXPECT_LT(energy_inconsistency(t->curve), 1.5 * e_base + 2e-4) << c;
    return F;
  };
  EXPECT_NEAR(with(1e-9), Fv, 1e-7 * Fv);
  const double F10 = with(10), F100 = with(100), F1e4 = with(1e4);
  EXPECT_NEAR(F1e4, Fg, 1e-3 * Fg);
  EXPECT_LT(F100 - Fg, 0.2 * (F10 - Fg)); // the gap closes like 1/c
  EXPECT_GT(F10, Fg);
  EXPECT_LT(F10, Fv);
}

namespace {
/// cases/<stem>.toml with [run] lines replaced (keys matched at line start), in `dir`.
std::string case_with(const std::string& dir, const std::string& stem, const std::map<std::string, std::string>& run) {
  std::ifstream in(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    for (const auto& [key, text] : run)
      if (line.rfind(key, 0) == 0) line = text;
    out << line << "\n";
  }
  const std::string p = dir + "/" + stem + ".toml";
  std::ofstream(p) << out.str();
  return p;
}

void expect_crosscheck_agrees(const std::string& stem, const std::string& max_def, int points) {
  SCOPED_TRACE(stem);
  const std::string dir = testcases::scratch_dir("effects_xc_" + stem);
  const std::string toml = case_with(dir, stem,
                                     {{"max_deformation", "max_deformation = \"" + max_def + "\""},
                                      {"points", "points = " + std::to_string(points) + "\nintegrator = \"odeint\""}});
  std::string out;
  const int rc = testcases::run_afmshell("crosscheck " + toml + " --out " + dir + "/xc", dir, out);
  std::printf("%s", out.c_str());
  EXPECT_EQ(rc, 0);
  std::ifstream f(dir + "/xc/crosscheck.json");
  ASSERT_TRUE(f.good());
  const auto j = nlohmann::json::parse(f);
  EXPECT_TRUE(j["agree"].get<bool>());
  EXPECT_LT(j["max_dF_rel"].get<double>(), 5e-3);
  EXPECT_EQ(j["interpolated_points"].get<int>(), 0);
  EXPECT_TRUE(j["run"]["complete"]["shooting"].get<bool>());
  EXPECT_TRUE(j["run"]["complete"]["fem"].get<bool>());
}
} // namespace

TEST(EffectsCurve, ShootingAndFemAgreeWithEachPhysicalEffect) {
  ASSERT_NE(testcases::repo_case("teaching_prestress").effects.prestretch, 1.0);
  ASSERT_TRUE(testcases::repo_case("teaching_plastic_bending").effects.yield_stress);
  ASSERT_GT(testcases::repo_case("teaching_drainage").effects.drainage_compliance, 0.0);
  expect_crosscheck_agrees("teaching_prestress", "200 nm", 12);
  expect_crosscheck_agrees("teaching_plastic_bending", "160 nm", 16); // through buckling (~75 nm)
  expect_crosscheck_agrees("teaching_drainage", "800 nm", 12);
}
