// `afmshell sweep` without curves: the grid syntax and order, the dimensionless groups solved
// for case inputs, the regime rule on analytic curves, the command's refusals (exit code 2).
// The sweeps that trace curves (threads, resume, failed points) are in test_sweep_slow.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "model/asymptotes.hpp"
#include "model/model.hpp"
#include "problems/cases.hpp"
#include "problems/cli.hpp"
#include "sim/case_keys.hpp"
#include "sim/sweep_grid.hpp"
#include "sim/sweep_groups.hpp"
#include "sim/sweep_regime.hpp"

namespace afm {
namespace {

std::string error_of(const std::string& vary) {
  try {
    sim::parse_axis(vary);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SweepGrid, LinearLogAndListRangesWithUnits) {
  auto a = sim::parse_axis("poisson_ratio=0.1:0.5:5");
  ASSERT_EQ(a.values.size(), 5u);
  EXPECT_EQ(a.spacing, "linear");
  EXPECT_EQ(a.values.front(), 0.1);
  EXPECT_EQ(a.values.back(), 0.5);
  EXPECT_NEAR(a.values[2], 0.3, 1e-15);

  a = sim::parse_axis("kb_hat=1e-6:1e-3:4:log");
  EXPECT_TRUE(a.group);
  ASSERT_EQ(a.values.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a.values[k] / std::pow(10.0, -6 + k), 1.0, 1e-12);

  a = sim::parse_axis("shell.radius=2um, 3.5 um,4e-6");
  EXPECT_EQ(a.key, "radius");
  EXPECT_EQ(a.spacing, "list");
  ASSERT_EQ(a.values.size(), 3u);
  EXPECT_DOUBLE_EQ(a.values[1], 3.5e-6);
  EXPECT_DOUBLE_EQ(a.values[2], 4e-6);

  a = sim::parse_axis("bending_modulus=1e-16 N*m:1e-15 N m:2");
  EXPECT_DOUBLE_EQ(a.values[0], 1e-16);
  EXPECT_DOUBLE_EQ(a.values[1], 1e-15);
  a = sim::parse_axis("cantilever.w0=1e-4");
  EXPECT_EQ(a.key, "cantilever.w0");
  EXPECT_EQ(a.values, std::vector<double>{1e-4});
  EXPECT_EQ(sim::parse_axis("PA_hat=0.5:0.5:1").values, std::vector<double>{0.5});
}

TEST(SweepGrid, BadRangesSayWhatIsAllowed) {
  EXPECT_NE(error_of("poisson_ratio").find("expected KEY=START:STOP:N"), std::string::npos);
  const std::string unknown = error_of("young=1:2:3");
  EXPECT_NE(unknown.find("unknown key young"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("kb_hat, PA_hat"), std::string::npos) << unknown;
  EXPECT_NE(error_of("radius=1um:2um:0").find("N = 0 must be in 1..100000"), std::string::npos);
  EXPECT_NE(error_of("radius=1um:2um:2.5").find("not a whole number"), std::string::npos);
  EXPECT_NE(error_of("kb_hat=0:1e-3:3:log").find("log spacing needs START and STOP > 0"), std::string::npos);
  EXPECT_NE(error_of("radius=1um:2um:3:cubic").find("neither log nor lin"), std::string::npos);
  EXPECT_NE(error_of("radius=1um:2um").find("2 fields"), std::string::npos);
  EXPECT_NE(error_of("radius=2 kg").find("radius"), std::string::npos);
  EXPECT_NE(error_of("radius=1um,,2um").find("empty value"), std::string::npos);
  EXPECT_NE(error_of("radius=").find("no RANGE"), std::string::npos);
}

TEST(SweepGrid, FirstAxisSlowest) {
  const model::Case c = testcases::soft_shell();
  const auto g = sim::make_grid({sim::parse_axis("radius=1um,2um"), sim::parse_axis("poisson_ratio=0.1,0.2,0.3")}, c);
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g.values(0), (std::vector<double>{1e-6, 0.1}));
  EXPECT_EQ(g.values(2), (std::vector<double>{1e-6, 0.3}));
  EXPECT_EQ(g.values(3), (std::vector<double>{2e-6, 0.1}));
  EXPECT_EQ(g.values(5), (std::vector<double>{2e-6, 0.3}));
  const model::Case p = sim::point_case(c, g, 4);
  EXPECT_EQ(p.shell.radius, 2e-6);
  EXPECT_EQ(p.shell.poisson_ratio, 0.2);
}

TEST(SweepGrid, AxesThatSetTheSameInputOrDoNotApplyAreRefused) {
  const model::Case lipid = testcases::soft_shell();
  EXPECT_THROW(sim::make_grid({sim::parse_axis("kb_hat=1e-4"), sim::parse_axis("bending_modulus=1e-16")}, lipid),
               std::invalid_argument);
  EXPECT_THROW(sim::make_grid({sim::parse_axis("w0=1e-4"), sim::parse_axis("cantilever.w0=2e-4")}, lipid),
               std::invalid_argument);
  EXPECT_THROW(sim::make_grid({sim::parse_axis("youngs_modulus=1e6")}, lipid), std::invalid_argument);
  const model::Case polymer = testcases::reissner_shell(1e-5);
  EXPECT_THROW(sim::make_grid({sim::parse_axis("kb_hat=1e-4"), sim::parse_axis("youngs_modulus=1e8")}, polymer),
               std::invalid_argument);
  EXPECT_NO_THROW(sim::make_grid({sim::parse_axis("kb_hat=1e-4"), sim::parse_axis("PA_hat=1")}, polymer));
  EXPECT_THROW(sim::make_grid({}, lipid), std::invalid_argument);
}

/// set_group then the model's own group: the requested value, and the other groups untouched.
void expect_groups_solved(const model::Case& base, const std::vector<std::pair<std::string, double>>& set) {
  model::Case c = base;
  const model::Groups before = model::make_model(base).groups;
  for (const auto& [g, v] : set) {
    sim::set_group(c, g, v);
    EXPECT_NEAR(sim::get_group(c, g) / v, 1.0, 1e-12) << g;
  }
  for (const auto& [g, v] : set) EXPECT_NEAR(sim::get_group(c, g) / v, 1.0, 1e-12) << g << " after the others";
  const model::Model m = model::make_model(c);
  EXPECT_NEAR(m.scales.tension / model::make_model(base).scales.tension, 1.0, 1e-14);
  EXPECT_EQ(m.scales.length, base.shell.radius);
  const auto untouched = [&](const char* g, double now, double then) {
    for (const auto& s : set)
      if (s.first == g) return;
    EXPECT_NEAR(now, then, 1e-14 * std::abs(then)) << g;
  };
  untouched("kb_hat", m.groups.kb_hat, before.kb_hat);
  untouched("PA_hat", m.groups.PA_hat, before.PA_hat);
  untouched("W0_hat", m.groups.W0_hat, before.W0_hat);
  untouched("dA_hat", m.groups.dA_hat, before.dA_hat);
  untouched("gamma_hat", m.groups.gamma_hat, before.gamma_hat);
}

TEST(SweepGroups, SetThenRecomputedFromTheModelIsTheRequestedValue) {
  const model::Case lipid = testcases::soft_shell();
  expect_groups_solved(lipid, {{"kb_hat", 3.7e-5}, {"PA_hat", 0.42}});
  expect_groups_solved(lipid, {{"W0_hat", 2e-3}, {"dA_hat", 0.01}, {"gamma_hat", 0.05}});
  model::Case c = lipid;
  sim::set_group(c, "kb_hat", 1e-4);
  EXPECT_NEAR(*c.shell.bending_modulus, 1e-4 * 0.2 * 4e-12, 1e-30); // kb^ chi R0^2
  EXPECT_NE(sim::group_statement(lipid, "kb_hat").find("bending_modulus"), std::string::npos);

  const model::Case polymer = testcases::reissner_shell(1e-5);
  expect_groups_solved(polymer, {{"kb_hat", 2.5e-6}, {"PA_hat", 3.0}});
  c = polymer;
  sim::set_group(c, "kb_hat", 2.5e-6);
  EXPECT_NEAR(*c.shell.thickness / c.shell.radius, std::sqrt(12 * (1 - 0.25) * 2.5e-6), 1e-15); // eqn (10)
  EXPECT_EQ(sim::group_inputs(polymer, "kb_hat"), (std::vector<std::string>{"thickness", "youngs_modulus"}));

  model::Case hamaker = lipid;
  hamaker.cantilever.potential = hamaker.substrate.potential = model::PotentialKind::Hamaker;
  hamaker.cantilever.hamaker = hamaker.substrate.hamaker = -1e-19;
  expect_groups_solved(hamaker, {{"A_hat", -3e-9}});
  EXPECT_THROW(sim::set_group(hamaker, "W0_hat", 1e-3), std::invalid_argument); // not its potential
  EXPECT_THROW(sim::set_group(c, "kb_hat", 0), std::invalid_argument);
  EXPECT_THROW(sim::set_group(c, "A_hat", 1e-9), std::invalid_argument);
  EXPECT_THROW(sim::set_group(c, "kb", 1e-9), std::invalid_argument);
}

/// A contact branch F(Delta_C) on n points up to `end` [m].
struct Branch {
  std::vector<double> dc, f;
};
template <class F>
Branch branch(double end, int n, F force) {
  Branch b;
  for (int i = 0; i <= n; ++i) {
    const double d = end * i / n;
    b.dc.push_back(d);
    b.f.push_back(force(d));
  }
  return b;
}

TEST(SweepRegime, AnalyticLawsAreNamedAsThePaperNamesThem) {
  const model::Model m = model::make_model(testcases::soft_shell()); // R0 = 2 um, gas, PA^ = 1.0
  const double R0 = m.scales.length, Fs = m.scales.force();
  const double k = 0.02; // N/m

  auto line = branch(400e-9, 40, [&](double d) { return k * d; });
  auto r = sim::classify_regime(line.dc, line.f, std::nullopt, m);
  EXPECT_EQ(r.sequence, "reissner");
  EXPECT_NEAR(*r.exponent_end, 1.0, 1e-12);
  EXPECT_NEAR(*r.linear_slope, k, 1e-12 * k);

  // eqn (17a) with the model's groups: Reissner, then the contact region's cubic term (16a)
  const auto f17 = [&](double d) { return model::asymptotes::at(m, d / R0).reissner_cubic_17a * Fs; };
  auto rc = branch(0.4 * R0, 40, f17);
  r = sim::classify_regime(rc.dc, rc.f, std::nullopt, m);
  EXPECT_EQ(r.sequence, "reissner>pressure") << *r.exponent_end;
  EXPECT_GT(*r.fluid_share, 0.1);
  EXPECT_LT(*r.linear_end, 0.4 * R0);

  // the same shape with an isobaric gas: the fluid carries nothing
  model::Case iso = testcases::soft_shell();
  iso.fluid.polytropic_exponent = 0;
  r = sim::classify_regime(rc.dc, rc.f, std::nullopt, model::make_model(iso));
  EXPECT_EQ(r.sequence, "reissner>stiffening");

  // eqn (16b) alone: cubic from the start
  auto cubic = branch(0.4 * R0, 40, [&](double d) { return model::asymptotes::cubic_16b(0.5 * d / R0) * Fs; });
  r = sim::classify_regime(cubic.dc, cubic.f, std::nullopt, m);
  EXPECT_EQ(r.sequence, "cubic");
  EXPECT_NEAR(*r.exponent_end, 3.0, 1e-9);

  // Reissner to Delta_b, then Pogorelov's square root (eqn 14), the tracer's event at Delta_b
  const double db = 100e-9;
  auto rp = branch(300e-9, 60, [&](double d) { return d <= db ? k * d : k * db * std::sqrt(d / db); });
  r = sim::classify_regime(rp.dc, rp.f, db, m);
  EXPECT_EQ(r.sequence, "reissner>pogorelov");
  EXPECT_NEAR(*r.exponent_end, 0.5, 1e-9);
  EXPECT_NEAR(*r.linear_slope, k, 1e-9 * k);
  EXPECT_EQ(*r.linear_end, db);
  // the same but stiffening again past buckling with the fluid's share (F ~ Delta^2 at the end)
  auto rpp = branch(0.4 * R0, 80, [&](double d) {
    return d <= db ? k * d : k * db * std::sqrt(d / db) + 5 * model::asymptotes::at(m, d / R0).cubic_16a * Fs;
  });
  r = sim::classify_regime(rpp.dc, rpp.f, db, m);
  EXPECT_EQ(r.sequence, "reissner>pogorelov>pressure") << *r.exponent_end;
  // ended at the buckling event (--stop-at buckling): no post-buckling test, and the event alone
  // decides even on a branch too short for the exponents
  EXPECT_EQ(sim::classify_regime(rpp.dc, rpp.f, db, m, false).sequence, "reissner>pogorelov");
  Branch four{{0, 4e-8, 8e-8, 1e-7}, {0, 8e-10, 1.6e-9, 1.7e-9}};
  EXPECT_TRUE(sim::classify_regime(four.dc, four.f, 8e-8, m).sequence.empty());
  EXPECT_EQ(sim::classify_regime(four.dc, four.f, 8e-8, m, false).sequence, "reissner>pogorelov");

  // curved down without a buckling event
  auto soft = branch(300e-9, 30, [&](double d) { return k * 1e-7 * std::sqrt(d / 1e-7); });
  EXPECT_EQ(sim::classify_regime(soft.dc, soft.f, std::nullopt, m).sequence, "reissner>softening");

  Branch two{{0, 1e-7}, {0, 1e-9}};
  r = sim::classify_regime(two.dc, two.f, std::nullopt, m);
  EXPECT_TRUE(r.sequence.empty());
  EXPECT_FALSE(r.note.empty());
  EXPECT_TRUE(sim::classify_regime({}, {}, std::nullopt, m).sequence.empty());
}

TEST(SweepRegime, TheEnvelopeSkipsTheFoldBack) {
  const model::Model m = model::make_model(testcases::soft_shell());
  // linear to 100 nm, back to 80 nm (a fold in z_cs), then on along Pogorelov's law
  Branch b = branch(100e-9, 20, [](double d) { return 0.02 * d; });
  for (double d : {95e-9, 90e-9, 85e-9, 80e-9}) b.dc.push_back(d), b.f.push_back(1.5e-9);
  for (int i = 1; i <= 20; ++i) {
    const double d = 100e-9 + i * 10e-9;
    b.dc.push_back(d), b.f.push_back(2e-9 * std::sqrt(d / 100e-9));
  }
  const auto r = sim::classify_regime(b.dc, b.f, 100e-9, m);
  EXPECT_EQ(r.sequence, "reissner>pogorelov");
  EXPECT_NEAR(*r.exponent_end, 0.5, 1e-9);
}

TEST(SweepCli, BadInputIsExitCodeTwoWithTheReason) {
  using testcases::run_afmshell;
  const std::string dir = testcases::scratch_dir("sweep_cli");
  const std::string c = std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml -o " + dir + "/out ";
  std::string out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary poisson_ratio", dir, out), 2);
  EXPECT_NE(out.find("expected KEY=START:STOP:N"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary youngs_modulus=1e6:2e6:2", dir, out), 2);
  EXPECT_NE(out.find("lipid"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary radius=1um:2um:0", dir, out), 2);
  EXPECT_NE(out.find("N = 0"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary \"kb_hat=-1:1e-3:3:log\"", dir, out), 2);
  EXPECT_NE(out.find("log spacing"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary bending=1:2:3", dir, out), 2);
  EXPECT_NE(out.find("unknown key bending"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary kb_hat=1e-4 --vary bending_modulus=1e-16", dir, out), 2);
  EXPECT_NE(out.find("both set bending_modulus"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary poisson_ratio=0.3:0.7:3", dir, out), 2); // 0.7 breaks the rule
  EXPECT_NE(out.find("sweep point 2: key poisson_ratio"), std::string::npos) << out;
  EXPECT_NE(out.find("must be in (-1, 0.5]"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary W0_hat=0,1e-3", dir, out), 2); // w0 = 0: no potential
  EXPECT_NE(out.find("w0 must be > 0"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary PA_hat=1 --at 50nm,,", dir, out), 2);
  EXPECT_NE(out.find("--at"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary PA_hat=1 --threads 0", dir, out), 2);
  EXPECT_EQ(run_afmshell("sweep " + c + "--vary PA_hat=1 --resume", dir, out), 2);
  EXPECT_NE(out.find("holds no sweep"), std::string::npos) << out;
}

} // namespace
} // namespace afm
