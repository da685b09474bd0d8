// `afmshell crosscheck` (issue 4, items 4 and 5): the curve comparison, shooting vs FEM on a
// short Definity curve (cases/definity_fig7.toml to Delta_C = 100 nm, 15 points, odeint), and
// --against with a CSV written from afmshell's own curve with a 2 % force perturbation.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>

#include "analysis/curve_compare.hpp"
#include "io/case_file.hpp"
#include "problems/run_curve.hpp"
#include "problems/run_fem_curve.hpp"
#include "problems/cases.hpp"
#include "sim/solver_factory.hpp"

using namespace afm;
namespace fs = std::filesystem;

namespace {
constexpr double kMaxDef = 100e-9;
constexpr int kPoints = 15;

model::Case short_definity() {
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  c.run.max_deformation = kMaxDef;
  c.run.points = kPoints;
  c.run.integrator = "odeint";
  return c;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("afm_crosscheck_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// The short Definity case as a TOML file (the binary reads case files only).
fs::path write_short_case(const fs::path& dir) {
  std::ifstream in(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("max_deformation", 0) == 0) line = "max_deformation = \"100 nm\"";
    else if (line.rfind("points", 0) == 0) line = "points = 15\nintegrator = \"odeint\"";
    else if (line.rfind("snapshots", 0) == 0) continue;
    out << line << "\n";
  }
  const fs::path p = dir / "definity_short.toml";
  std::ofstream(p) << out.str();
  return p;
}

int run(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
} // namespace

TEST(Crosscheck, IdenticalCurvesGiveZero) {
  analysis::SampledCurve a;
  a.label = "a";
  for (int i = 1; i <= 10; ++i) {
    a.delta_c.push_back(i * 1e-8);
    a.force.push_back(1e-9 * i + 1e-11 * i * i);
    a.gas_pressure.push_back(101325 + i);
    for (int k = 0; k < 5; ++k) a.energies[k].push_back(1e-17 * (k + 1) * i);
  }
  a.buckling_known = true;
  a.buckling_delta_c = 5e-8;
  analysis::SampledCurve b = a;
  b.label = "b";
  const auto c = analysis::compare_curves(a, b, 5e-3);
  EXPECT_EQ(c.max_df, 0.0);
  EXPECT_EQ(c.max_df_rel, 0.0);
  EXPECT_FALSE(c.parting_delta_c);
  EXPECT_TRUE(c.agree());
  ASSERT_TRUE(c.buckling_a && c.buckling_b);
  EXPECT_EQ(*c.buckling_b - *c.buckling_a, 0.0);
  for (const auto& q : c.others) {
    EXPECT_TRUE(q.available) << q.name;
    EXPECT_EQ(q.max_abs, 0.0) << q.name;
  }
  path::Profile p;
  for (int i = 0; i <= 50; ++i) {
    p.r.push_back(std::sin(M_PI * i / 50));
    p.z.push_back(1 - std::cos(M_PI * i / 50));
  }
  EXPECT_EQ(analysis::profile_distance(p, p), 0.0);
  // a differing curve parts where the difference first exceeds the tolerance
  b.force[6] *= 1.1;
  const auto d = analysis::compare_curves(a, b, 5e-3);
  ASSERT_TRUE(d.parting_delta_c);
  EXPECT_DOUBLE_EQ(*d.parting_delta_c, a.delta_c[6]);
  EXPECT_FALSE(d.agree());
}

TEST(Crosscheck, InterpolatedPointsAreFlaggedAndTheirErrorAllowed) {
  // A sample interpolated along a traced curve carries its interpolation-error estimate: the
  // allowance at that point is the tolerance plus that estimate, the report names the point,
  // and a difference beyond tolerance + estimate still disagrees.
  analysis::SampledCurve a;
  a.label = "a";
  for (int i = 1; i <= 10; ++i) {
    a.delta_c.push_back(i * 1e-8);
    a.force.push_back(1e-9 * i);
  }
  analysis::SampledCurve b = a;
  b.label = "b";
  b.interpolated_at.assign(10, false);
  b.interpolation_error.assign(10, 0.0);
  b.interpolated_at[3] = true;
  b.interpolation_error[3] = 0.2e-9; // 2 % of F_max
  b.force[3] += 0.15e-9;             // 1.5 % of F_max: beyond the tolerance, within tolerance + estimate
  const auto c = analysis::compare_curves(a, b, 5e-3);
  EXPECT_NEAR(c.max_df_rel, 0.015, 1e-12);
  EXPECT_EQ(c.interpolated_points, 1);
  ASSERT_EQ(c.allowance.size(), 10u);
  EXPECT_NEAR(c.allowance[3], 5e-3 * 1e-8 + 0.2e-9, 1e-21);
  EXPECT_NEAR(c.allowance[2], 5e-3 * 1e-8, 1e-21);
  EXPECT_TRUE(c.agree());
  const std::string rep = analysis::format_report(c);
  EXPECT_NE(rep.find("interpolated"), std::string::npos) << rep;
  const auto j = analysis::to_json(c);
  EXPECT_EQ(j["interpolated_points"].get<int>(), 1);
  EXPECT_TRUE(j["curve"][3]["interpolated"].get<bool>());
  EXPECT_FALSE(j["curve"][2]["interpolated"].get<bool>());
  // beyond tolerance + estimate: disagree, parting there
  b.force[3] += 0.2e-9; // 3.5 % against an allowance of 2.5 %
  const auto d = analysis::compare_curves(a, b, 5e-3);
  EXPECT_FALSE(d.agree());
  ASSERT_TRUE(d.parting_delta_c);
  EXPECT_DOUBLE_EQ(*d.parting_delta_c, a.delta_c[3]);
  // the same difference at an exact point disagrees at once
  b = a;
  b.force[3] += 0.15e-9;
  EXPECT_FALSE(analysis::compare_curves(a, b, 5e-3).agree());
}

TEST(Crosscheck, ShootingAndFemAgreeOnShortDefinity) {
  const model::Case c = short_definity();
  auto shoot = testcases::trace(c, kPoints, c.run.tolerance, 0, "odeint");
  auto fem = testcases::trace_fem(c, kPoints, 400);
  ASSERT_TRUE(shoot->curve.complete) << shoot->curve.reason;
  ASSERT_TRUE(fem->curve.complete) << fem->curve.reason;
  std::vector<double> grid;
  for (int k = 1; k <= kPoints; ++k) grid.push_back(kMaxDef * k / kPoints);
  Eigen::VectorXd us, uf;
  const auto ss = analysis::sample_curve(*shoot->solver, shoot->model, shoot->curve, grid, "shooting", &us);
  const auto sf = analysis::sample_curve(*fem->solver, fem->model, fem->curve, grid, "fem", &uf);
  EXPECT_EQ(ss.interpolated, 0);
  EXPECT_EQ(sf.interpolated, 0);
  ASSERT_EQ(sf.how.size(), grid.size());
  for (size_t k = 0; k < grid.size(); ++k) {
    EXPECT_FALSE(sf.interpolated_at[k]);
    EXPECT_EQ(sf.interpolation_error[k], 0.0);
  }
  auto cmp = analysis::compare_curves(ss, sf, 5e-3);
  ASSERT_GT(us.size(), 0);
  ASSERT_GT(uf.size(), 0);
  cmp.shape_distance = analysis::profile_distance(shoot->solver->profile(us), fem->solver->profile(uf)) * c.shell.radius;
  std::printf("%s", analysis::format_report(cmp).c_str());
  EXPECT_LT(cmp.max_df_rel, 5e-3);
  EXPECT_GT(cmp.max_df_rel, 0.0);
  EXPECT_TRUE(cmp.agree());
  EXPECT_LT(*cmp.shape_distance, 1e-11); // same material points: ~6e-15 m observed
}

TEST(Crosscheck, AgainstPerturbedCsvFindsWhereTheyPart) {
  const fs::path dir = scratch("against");
  const fs::path toml = write_short_case(dir);
  const std::string bin = AFM_BINARY;
  ASSERT_EQ(run("'" + bin + "' curve '" + toml.string() + "' --out '" + (dir / "own").string() +
                "' --no-plot -q"), 0);
  // afmshell's own curve.csv (16 columns: delta_c_m and force_N are picked out), then the
  // same curve in other units with F raised by 2 % beyond Delta_C = 50 nm.
  const auto own = analysis::read_force_csv((dir / "own" / "curve.csv").string());
  ASSERT_GT(own.delta_c.size(), 10u);
  const fs::path csv = dir / "other_code.csv";
  {
    std::ofstream f(csv);
    f << "Deformation (nm),Force (nN)\n";
    char buf[128];
    for (size_t i = 0; i < own.delta_c.size(); ++i) {
      const double F = own.force[i] * (own.delta_c[i] > 50e-9 ? 1.02 : 1.0);
      std::snprintf(buf, sizeof buf, "%.12g,%.12g\n", own.delta_c[i] * 1e9, F * 1e9);
      f << buf;
    }
  }
  const fs::path out = dir / "cc";
  const int rc = run("'" + bin + "' crosscheck '" + toml.string() + "' --against '" + csv.string() + "' --out '" +
                     out.string() + "' > '" + (dir / "stdout.txt").string() + "'");
  std::ifstream so(dir / "stdout.txt");
  std::stringstream text;
  text << so.rdbuf();
  std::printf("%s", text.str().c_str());
  EXPECT_EQ(rc, 4);
  const auto j = nlohmann::json::parse(std::ifstream(out / "crosscheck.json"));
  ASSERT_FALSE(j["parting_delta_c_m"].is_null());
  const double part = j["parting_delta_c_m"].get<double>();
  EXPECT_GT(part, 40e-9);
  EXPECT_LT(part, 60e-9);
  EXPECT_NEAR(j["max_dF_rel"].get<double>(), 0.02 * 1.0 / 1.02, 2e-3); // 2 % at the largest force
  EXPECT_NE(text.str().find("part at Delta_C"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Crosscheck, UnknownUnitsGiveAClearError) {
  const fs::path dir = scratch("units");
  const fs::path csv = dir / "bad.csv";
  std::ofstream(csv) << "delta_c_furlong,force_N\n1,2\n";
  try {
    analysis::read_force_csv(csv.string());
    FAIL() << "no error for unknown units";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.csv"), std::string::npos) << msg;
    EXPECT_NE(msg.find("delta_c_furlong,force_N"), std::string::npos) << msg;
    EXPECT_NE(msg.find("furlong"), std::string::npos) << msg;
    EXPECT_NE(msg.find("nm"), std::string::npos) << msg; // says what is allowed
  }
  std::ofstream(csv) << "time_s,voltage_V\n1,2\n";
  EXPECT_THROW(analysis::read_force_csv(csv.string()), std::runtime_error);
  std::ofstream(csv) << "displacement [um], force [uN]\n0.01,abc\n";
  try {
    analysis::read_force_csv(csv.string());
    FAIL() << "no error for a value that does not parse";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("abc"), std::string::npos) << e.what();
  }
  std::ofstream(csv) << "displacement [um], force [uN]\n0.01,0.002\n";
  const auto ok = analysis::read_force_csv(csv.string());
  ASSERT_EQ(ok.delta_c.size(), 1u);
  EXPECT_DOUBLE_EQ(ok.delta_c[0], 1e-8);
  EXPECT_DOUBLE_EQ(ok.force[0], 2e-9);
  fs::remove_all(dir);
}

TEST(Crosscheck, AnExactSolveMustPassTheAcceptanceTest) {
  // The soft shell's short curve; then an exact solve inside it, with the model's acceptance
  // test (passes, as the curve's points did), without it, and against a copy of the model whose
  // cantilever potential is regularised below a gap of 1 R0 (every state in the film's zone).
  model::Case c = testcases::soft_shell();
  c.run.integrator = "odeint";
  c.run.max_deformation = 20e-9;
  c.run.points = 5;
  const model::Model m = model::make_model(c);
  nlohmann::json settings;
  auto solver = sim::make_solver(m, c, settings);
  const path::ForceCurve curve = path::trace_curve(*solver, m, sim::path_settings(c, m));
  ASSERT_TRUE(curve.complete) << curve.reason;
  const double d = 0.5 * (curve.points[1].delta_c + curve.points[2].delta_c);

  const analysis::ExactSolve with = analysis::solve_at_delta_c(*solver, curve, d, &m);
  ASSERT_TRUE(with.ok) << with.how;
  const analysis::ExactSolve without = analysis::solve_at_delta_c(*solver, curve, d);
  ASSERT_TRUE(without.ok) << without.how;
  EXPECT_NEAR(with.obs.force, without.obs.force, 1e-8 * std::abs(without.obs.force)); // the same state, to Newton's tolerance

  model::Model strict = m;
  strict.cantilever.potential.delta_reg = 1.0;
  const analysis::ExactSolve refused = analysis::solve_at_delta_c(*solver, curve, d, &strict);
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.how.find("not acceptable: the film at the cantilever thinned"), std::string::npos) << refused.how;
}
