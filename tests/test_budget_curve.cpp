// The run's budget (issue 15: a run ends with a reason, its outputs complete) and the outputs
// that say what was done (issue 10 item 5): a budget of solves, a wall time or a cancellation
// flag stops trace_curve with the points solved so far, unchanged, and the reason naming the
// budget; `afmshell curve --max-solves` writes complete files marked stopped and exits 3;
// curve.csv's solve_flags column; crosscheck follows [run] continuation.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <nlohmann/json.hpp>

#include "io/case_file.hpp"
#include "problems/cli.hpp"
#include "sim/solver_factory.hpp"

using namespace afm;
namespace fs = std::filesystem;

namespace {

// The soft lipid shell of test_cli: 5 points to 20 nm, ~30 solves, ~1 s with odeint.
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

std::string dir() { return testcases::scratch_dir("budget"); }

std::string write_case(const std::string& name, const std::string& extra_run = "") {
  const std::string p = dir() + "/" + name + ".toml";
  std::ofstream(p) << kCase << extra_run;
  return p;
}

path::ForceCurve trace(const model::Case& c, const path::BudgetLimits& b,
                       const std::function<void(double, const path::Observables&)>& progress = nullptr,
                       const path::ContinuationPolicy& policy = {}) {
  const model::Model m = model::make_model(c);
  nlohmann::json settings;
  auto solver = sim::make_solver(m, c, settings);
  path::PathSettings ps = sim::path_settings(c, m);
  ps.budget = b;
  ps.policy = policy;
  ps.progress = progress;
  return path::trace_curve(*solver, m, ps);
}

model::Case read(const std::string& extra_run = "") { return io::read_case(write_case("lib", extra_run)); }

double fmax(const path::ForceCurve& c) {
  double f = 0;
  for (const auto& p : c.points) f = std::max(f, std::abs(p.obs.force));
  return f;
}

} // namespace

TEST(BudgetCurve, SolveBudgetKeepsThePointsSolvedSoFarUnchanged) {
  const model::Case c = read();
  const path::ForceCurve full = trace(c, {});
  ASSERT_TRUE(full.complete) << full.reason;
  ASSERT_GE(full.points.size(), 5u);
  EXPECT_EQ(full.budget_stop, path::BudgetStop::None);
  // Two solves short of the full run: its last points are missing, the others are the same
  // equilibria (the budget only refuses solves, it does not change the path).
  path::BudgetLimits b;
  b.max_solves = full.solves - 2;
  const path::ForceCurve cut = trace(c, b);
  EXPECT_FALSE(cut.complete);
  EXPECT_EQ(cut.budget_stop, path::BudgetStop::MaxSolves);
  EXPECT_EQ(cut.solves, b.max_solves);
  EXPECT_NE(cut.reason.find("max_solves = " + std::to_string(b.max_solves)), std::string::npos) << cut.reason;
  ASSERT_GE(cut.points.size(), 1u);
  ASSERT_LT(cut.points.size(), full.points.size());
  for (std::size_t i = 0; i < cut.points.size(); ++i) {
    EXPECT_NEAR(cut.points[i].obs.force, full.points[i].obs.force, 1e-12 * fmax(full)) << i;
    EXPECT_NEAR(cut.points[i].delta_c, full.points[i].delta_c, 1e-12) << i;
  }
  // A budget the run does not reach changes nothing.
  b.max_solves = full.solves;
  const path::ForceCurve enough = trace(c, b);
  EXPECT_TRUE(enough.complete) << enough.reason;
  EXPECT_EQ(enough.points.size(), full.points.size());
}

TEST(BudgetCurve, CancellationAndTimeLimitStopAtTheNextSolve) {
  const model::Case c = read();
  std::atomic<bool> cancel{false};
  path::BudgetLimits b;
  b.cancel = &cancel;
  // Cancelled from the progress callback at the first contact point (the zero-force root).
  const path::ForceCurve cut = trace(c, b, [&](double, const path::Observables&) { cancel = true; });
  EXPECT_FALSE(cut.complete);
  EXPECT_EQ(cut.budget_stop, path::BudgetStop::Cancelled);
  EXPECT_EQ(cut.points.size(), 1u); // the zero-force point; no solve after the flag
  EXPECT_NE(cut.reason.find("cancelled"), std::string::npos) << cut.reason;
  path::BudgetLimits t;
  t.time_limit = 1e-12;
  const path::ForceCurve none = trace(c, t);
  EXPECT_EQ(none.budget_stop, path::BudgetStop::TimeLimit);
  EXPECT_EQ(none.solves, 0);
  EXPECT_TRUE(none.points.empty());
  EXPECT_NE(none.reason.find("time_limit = 1e-12 s"), std::string::npos) << none.reason;
}

TEST(BudgetCurve, CaseFileAndCommandLineReadTheBudget) {
  const model::Case c = read("max_solves = 12\ntime_limit = \"1.5 min\"\n");
  EXPECT_EQ(c.run.max_solves, 12);
  EXPECT_DOUBLE_EQ(c.run.time_limit, 90.0);
  const model::Model m = model::make_model(c);
  const path::PathSettings ps = sim::path_settings(c, m);
  EXPECT_EQ(ps.budget.max_solves, 12);
  EXPECT_DOUBLE_EQ(ps.budget.time_limit, 90.0);
  EXPECT_THROW(read("max_solves = -1\n"), std::invalid_argument);
  EXPECT_THROW(read("time_limit = \"2 nm\"\n"), std::invalid_argument);
  std::string out;
  EXPECT_EQ(testcases::run_afmshell("curve " + write_case("neg") + " --time-limit=-3 --no-plot --out " + dir() + "/neg",
                                    dir(), out), 2) << out;
  EXPECT_NE(out.find("--time-limit -3"), std::string::npos) << out;
}

TEST(BudgetCurve, CommandLineBudgetWritesCompleteFilesMarkedStopped) {
  const std::string out_dir = dir() + "/cut";
  std::string out;
  const int rc = testcases::run_afmshell("curve " + write_case("cli") + " --max-solves 25 --no-plot --out " + out_dir,
                                         dir(), out);
  EXPECT_EQ(rc, 3) << out;
  EXPECT_NE(out.find("max_solves = 25"), std::string::npos) << out;
  const auto meta = nlohmann::json::parse(testcases::slurp(out_dir + "/metadata.json"));
  EXPECT_EQ(meta["status"], "stopped");
  EXPECT_EQ(meta["budget"]["stopped_by"], "max_solves");
  EXPECT_EQ(meta["budget"]["max_solves"], 25);
  EXPECT_EQ(meta["solver"]["solves"], 25);
  EXPECT_NE(meta["reason"].get<std::string>().find("max_solves = 25"), std::string::npos);
  const std::string csv = testcases::slurp(out_dir + "/curve.csv");
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  EXPECT_EQ(rows, meta["points"].get<long>());
  EXPECT_GE(rows, 1);
  EXPECT_LT(rows, 5);
  EXPECT_EQ(csv.back(), '\n');
  // The snapshots beyond the kept points are not solved; metadata.json says so for each.
  ASSERT_EQ(meta["snapshots"].size(), 4u);
  for (const auto& s : meta["snapshots"]) {
    if (s["exact"].get<bool>()) continue;
    EXPECT_FALSE(s["failure"].is_null()) << s.dump();
  }
  for (const auto& e : fs::recursive_directory_iterator(out_dir))
    EXPECT_EQ(e.path().string().find(".part"), std::string::npos) << e.path();
}

TEST(BudgetCurve, CleanRunHasZeroSolveFlagsAndTheTolerancesUsed) {
  const std::string out_dir = dir() + "/clean";
  std::string out;
  ASSERT_EQ(testcases::run_afmshell("curve " + write_case("clean") + " --no-plot --out " + out_dir, dir(), out), 0)
      << out;
  std::ifstream f(out_dir + "/curve.csv");
  std::string header, line;
  std::getline(f, header);
  const auto ends_with = [](const std::string& s, const std::string& e) {
    return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
  };
  ASSERT_TRUE(ends_with(header, ",ring_contact,solve_flags")) << header;
  int rows = 0;
  while (std::getline(f, line)) {
    ++rows;
    EXPECT_TRUE(ends_with(line, ",0")) << line;
  }
  EXPECT_GE(rows, 5);
  const auto meta = nlohmann::json::parse(testcases::slurp(out_dir + "/metadata.json"));
  EXPECT_EQ(meta["solve_flags"]["loosened_points"], 0);
  EXPECT_EQ(meta["solve_flags"]["retried_points"], 0);
  // Newton's tolerance as used: tied to the integration's, max(1e-9, rtol) with rtol 1e-8
  const auto& st = meta["solver"]["settings"];
  EXPECT_DOUBLE_EQ(st["newton_fnormtol"].get<double>(), 1e-8);
  EXPECT_DOUBLE_EQ(st["newton_accept_residual"].get<double>(), 1e-7);
  EXPECT_DOUBLE_EQ(st["residual_pass_rtol"].get<double>(), 1e-8); // odeint: residual passes at rtol
  for (const auto& s : meta["snapshots"]) {
    EXPECT_TRUE(s["exact"].get<bool>()) << s.dump();
    EXPECT_TRUE(s["failure"].is_null()) << s.dump();
    EXPECT_TRUE(fs::exists(out_dir + "/" + s["file"].get<std::string>())) << s.dump();
  }
}

TEST(BudgetCurve, CrosscheckFollowsTheCaseContinuation) {
  const std::string base = dir() + "/xc";
  std::string out;
  const std::string arclength = write_case("xc_arclength", "continuation = \"arclength\"\n");
  ASSERT_EQ(testcases::run_afmshell("curve " + arclength + " --no-plot --out " + base + "/curve", dir(), out), 0) << out;
  // the curve's own points as the other code's curve: two columns with units in the header
  std::ifstream f(base + "/curve/curve.csv");
  std::string line;
  std::getline(f, line);
  std::ofstream against(base + "/against.csv");
  against << "delta_c_m,force_N\n";
  while (std::getline(f, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1), c3 = line.find(',', c2 + 1);
    against << line.substr(c1 + 1, c2 - c1 - 1) << "," << line.substr(c2 + 1, c3 - c2 - 1) << "\n";
  }
  against.close();
  const int rc = testcases::run_afmshell("crosscheck " + arclength + " --against " + base + "/against.csv --out " +
                                             base + "/check",
                                         dir(), out);
  EXPECT_EQ(rc, 0) << out;
  const auto j = nlohmann::json::parse(testcases::slurp(base + "/check/crosscheck.json"));
  EXPECT_EQ(j["run"]["continuation"], "arclength") << j.dump();
  EXPECT_NE(out.find("arclength continuation"), std::string::npos) << out;
}

TEST(BudgetCurve, TimeLimitAndInterruptWriteTheCurveSoFar) {
  // 2000 points: tens of seconds, far beyond either stop.
  std::string body = kCase;
  body.replace(body.find("points = 5"), 10, "points = 2000");
  const std::string p = dir() + "/long.toml";
  std::ofstream(p) << body;
  std::string out;
  const std::string timed = dir() + "/timed";
  EXPECT_EQ(testcases::run_afmshell("curve " + p + " --time-limit \"0.5 s\" --no-plot -q --out " + timed, dir(), out), 3)
      << out;
  auto meta = nlohmann::json::parse(testcases::slurp(timed + "/metadata.json"));
  EXPECT_EQ(meta["budget"]["stopped_by"], "time_limit");
  EXPECT_DOUBLE_EQ(meta["budget"]["time_limit_s"].get<double>(), 0.5);
  EXPECT_LT(meta["points"].get<int>(), 2000);
  EXPECT_LT(meta["solver"]["seconds"].get<double>(), 5.0);
  EXPECT_NE(out.find("time_limit = 0.5 s"), std::string::npos) << out;
  // SIGINT during the path following: the curve so far, marked stopped, exit code 3.
  const std::string killed = dir() + "/interrupted";
  const std::string cmd = std::string(AFM_BINARY) + " curve " + p + " --no-plot -q --out " + killed + " > " + dir() +
                          "/int.log 2>&1 & pid=$!; sleep 1; kill -INT $pid; wait $pid";
  const int st = std::system(("sh -c '" + cmd + "'").c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 3) << testcases::slurp(dir() + "/int.log");
  meta = nlohmann::json::parse(testcases::slurp(killed + "/metadata.json"));
  EXPECT_EQ(meta["status"], "stopped");
  EXPECT_EQ(meta["budget"]["stopped_by"], "cancelled");
  EXPECT_NE(meta["reason"].get<std::string>().find("interrupted"), std::string::npos);
  const std::string csv = testcases::slurp(killed + "/curve.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n') - 1, meta["points"].get<long>());
}

TEST(BudgetCurve, ThePolicysNumbersAreTheOnesTheTracerUses) {
  // No Illinois iteration allowed: the zero-force point cannot be located from the bracket alone.
  path::ContinuationPolicy p;
  p.root_max_iterations = 0;
  const path::ForceCurve c = trace(read(), {}, nullptr, p);
  EXPECT_FALSE(c.complete);
  EXPECT_NE(c.reason.find("zero-force point"), std::string::npos) << c.reason;
  // Pole-height steps that may only shrink, never grow: more solves for the same reach.
  path::ContinuationPolicy q;
  q.step_grow_limit = 1.0;
  q.step_growth_unadvanced = 1.0;
  const path::ForceCurve d = trace(read(), {}, nullptr, q);
  const path::ForceCurve e = trace(read(), {});
  ASSERT_TRUE(e.complete) << e.reason;
  EXPECT_NE(d.solves, e.solves) << d.solves << " vs " << e.solves << ": " << d.reason;
}
