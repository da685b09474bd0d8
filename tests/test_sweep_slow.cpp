// Sweeps that trace curves (very short ones: the Definity bubble to Delta_C = 40 nm on 4
// points with the odeint integrator, ~0.2 s each): the table does not depend on the thread
// count, an interrupted sweep resumes without recomputing, a failed point is a row with its
// reason, and the command's own resume and refusal.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "problems/cases.hpp"
#include "problems/cli.hpp"
#include "sim/sweep.hpp"
#include "sim/sweep_table.hpp"

namespace afm {
namespace {
namespace fs = std::filesystem;

sim::SweepSpec tiny_sweep(const std::string& dir, std::vector<std::string> vary, int threads) {
  sim::SweepSpec s;
  s.base = testcases::definity(40e-9);
  s.base.run.points = 4;
  s.base.run.integrator = "odeint";
  s.case_identity = "definity, 40 nm, 4 points, odeint";
  std::vector<sim::SweepAxis> axes;
  for (const auto& v : vary) axes.push_back(sim::parse_axis(v));
  s.grid = sim::make_grid(std::move(axes), s.base);
  s.at_m = {10e-9, 30e-9, 100e-9};
  s.threads = threads;
  s.dir = dir;
  return s;
}

sim::SweepResult run(const sim::SweepSpec& s) {
  sim::prepare_sweep_dir(s, false, false);
  const sim::SweepResult r = sim::run_sweep(s);
  sim::write_sweep(s, r);
  return r;
}

TEST(Sweep, OneAndTwoThreadsWriteTheSameTableAndCurves) {
  const std::string dir = testcases::scratch_dir("sweep_threads");
  const std::vector<std::string> vary{"kb_hat=3e-4,1e-3", "PA_hat=0.5:1.1:2"};
  const auto one = tiny_sweep(dir + "/one", vary, 1), two = tiny_sweep(dir + "/two", vary, 2);
  const sim::SweepResult r1 = run(one), r2 = run(two);
  EXPECT_EQ(r1.threads, 1);
  EXPECT_EQ(r2.threads, 2);
  const std::string t1 = testcases::slurp(dir + "/one/sweep.csv");
  ASSERT_FALSE(t1.empty());
  EXPECT_EQ(t1, testcases::slurp(dir + "/two/sweep.csv"));
  for (std::size_t i = 0; i < one.grid.size(); ++i) {
    EXPECT_EQ(r1.points[i].status, "complete") << r1.points[i].reason;
    const std::string c1 = testcases::slurp(sim::point_dir(one, i) + "/curve.csv");
    EXPECT_GT(c1.size(), 100u);
    EXPECT_EQ(c1, testcases::slurp(sim::point_dir(two, i) + "/curve.csv")) << i;
  }
  // rows in grid order, F at 30 nm given, at 100 nm (beyond the curve) empty
  const auto row = sim::sweep_row(one, r1.points[3]);
  const auto head = sim::sweep_header(one);
  EXPECT_EQ(row[0], "3");
  EXPECT_EQ(row[1], "0.001");
  EXPECT_EQ(row[2], "1.1");
  EXPECT_FALSE(row[head.size() - 2].empty());
  EXPECT_TRUE(row.back().empty());
}

TEST(Sweep, AnInterruptedSweepResumesWithoutRecomputing) {
  const std::string dir = testcases::scratch_dir("sweep_resume") + "/out";
  const auto s = tiny_sweep(dir, {"PA_hat=0.5,0.8,1.1"}, 2);
  run(s);
  const std::string table = testcases::slurp(dir + "/sweep.csv");
  fs::remove(sim::point_dir(s, 1) + "/metadata.json"); // killed while point 1 ran
  fs::remove(dir + "/sweep.csv");
  const auto t0 = fs::last_write_time(sim::point_dir(s, 0) + "/curve.csv");
  std::size_t resumed_reports = 0;
  sim::prepare_sweep_dir(s, true, false);
  const sim::SweepResult r = sim::run_sweep(s, [&](const sim::SweepProgress&, const sim::PointRecord& p) {
    resumed_reports += p.resumed;
  });
  sim::write_sweep(s, r);
  EXPECT_EQ(r.resumed, 2u);
  EXPECT_EQ(resumed_reports, 2u);
  EXPECT_TRUE(r.points[0].resumed);
  EXPECT_FALSE(r.points[1].resumed);
  EXPECT_EQ(fs::last_write_time(sim::point_dir(s, 0) + "/curve.csv"), t0);
  EXPECT_EQ(testcases::slurp(dir + "/sweep.csv"), table);
  // another grid in the same folder is refused, unless fresh
  const auto other = tiny_sweep(dir, {"PA_hat=0.5,0.8"}, 1);
  EXPECT_THROW(sim::prepare_sweep_dir(other, false, false), std::invalid_argument);
  EXPECT_NO_THROW(sim::prepare_sweep_dir(other, false, true));
  EXPECT_FALSE(fs::exists(sim::point_dir(s, 2)));
}

TEST(Sweep, ShardsThenTheLastOneGiveTheSerialTable) {
  const std::string dir = testcases::scratch_dir("sweep_shards");
  const std::vector<std::string> vary{"PA_hat=0.5,0.8,1.1"};
  run(tiny_sweep(dir + "/serial", vary, 1));
  auto s = tiny_sweep(dir + "/sharded", vary, 1);
  s.shards = 2;
  s.shard = 1;
  sim::prepare_sweep_dir(s, false, false);
  const sim::SweepResult first = sim::run_sweep(s);
  EXPECT_FALSE(first.all_recorded);
  EXPECT_TRUE(first.points[0].status.empty());
  EXPECT_EQ(first.points[1].status, "complete");
  s.shard = 0;
  sim::prepare_sweep_dir(s, false, false);
  const sim::SweepResult last = sim::run_sweep(s);
  ASSERT_TRUE(last.all_recorded);
  EXPECT_EQ(last.resumed, 1u);
  sim::write_sweep(s, last);
  EXPECT_EQ(testcases::slurp(dir + "/sharded/sweep.csv"), testcases::slurp(dir + "/serial/sweep.csv"));
}

TEST(Sweep, WarmStartedChainsAgreeWithColdPointsAndDoNotDependOnThreadsShardsOrResuming) {
  const std::string dir = testcases::scratch_dir("sweep_warm");
  const std::vector<std::string> vary{"kb_hat=3e-4,1e-3", "PA_hat=0.5:1.1:3"}; // two chains of 3
  const auto cold = tiny_sweep(dir + "/cold", vary, 2);
  const sim::SweepResult rc = run(cold);
  auto warm = [&](const std::string& name, int threads) {
    auto s = tiny_sweep(dir + "/" + name, vary, threads);
    s.warm_start = true;
    return s;
  };
  const auto w1 = warm("w1", 1), w2 = warm("w2", 2);
  const sim::SweepResult r1 = run(w1), r2 = run(w2);
  const std::string table = testcases::slurp(dir + "/w1/sweep.csv");
  EXPECT_EQ(table, testcases::slurp(dir + "/w2/sweep.csv"));
  EXPECT_EQ(r2.threads, 2);
  const auto head = sim::sweep_header(w1);
  for (std::size_t i = 0; i < w1.grid.size(); ++i) {
    ASSERT_EQ(r1.points[i].status, "complete") << r1.points[i].reason;
    EXPECT_EQ(r1.points[i].warm_started, i % 3 != 0) << i; // a chain's first point starts cold
    EXPECT_EQ(testcases::slurp(sim::point_dir(w1, i) + "/curve.csv"), testcases::slurp(sim::point_dir(w2, i) + "/curve.csv"));
    // the same contact branch as from the sphere: each point's Delta_C to 1e-6 of the step,
    // its F to 1e-6 of the curve's largest (F_at near Delta_C = 0 differs more: the cold curve's
    // approach points shape the interpolant there, docs/sweeps.md)
    const auto& w = r1.points[i];
    const auto& c = rc.points[i];
    ASSERT_EQ(w.delta_c_m.size(), c.delta_c_m.size()) << i;
    const double f_max = *std::max_element(c.force_N.begin(), c.force_N.end());
    for (std::size_t j = 0; j < c.delta_c_m.size(); ++j) {
      EXPECT_NEAR(w.delta_c_m[j], c.delta_c_m[j], 1e-6 * 40e-9 / 3) << i << " " << j;
      EXPECT_NEAR(w.force_N[j], c.force_N[j], 1e-6 * f_max) << i << " " << j;
    }
    EXPECT_TRUE(w.approach_delta_c_m.empty() == w.warm_started) << i;
    const std::size_t regime = std::find(head.begin(), head.end(), "regime") - head.begin();
    ASSERT_LT(regime, head.size());
    EXPECT_EQ(sim::sweep_row(w1, w)[regime], sim::sweep_row(cold, c)[regime]) << i;
  }
  // two shards (whole chains), the second resuming the first's: the same table
  auto sh = warm("shards", 1);
  sh.shards = 2;
  sh.shard = 1;
  sim::prepare_sweep_dir(sh, false, false);
  EXPECT_FALSE(sim::run_sweep(sh).all_recorded);
  fs::remove(sim::point_dir(sh, 4) + "/metadata.json"); // killed in point 4: resumed from point 3's state
  sh.shard = 0;
  sim::prepare_sweep_dir(sh, false, false);
  EXPECT_FALSE(sim::run_sweep(sh).all_recorded);
  sh.shards = 1;
  EXPECT_EQ(run(sh).resumed, 5u);
  EXPECT_EQ(testcases::slurp(dir + "/shards/sweep.csv"), table);
}

TEST(Sweep, AFailedPointIsARowWithItsReason) {
  const std::string dir = testcases::scratch_dir("sweep_failed") + "/out";
  auto s = tiny_sweep(dir, {"W0_hat=0,5.2e-4"}, 2); // w0 = 0: make_model refuses the point
  const sim::SweepResult r = run(s);
  EXPECT_EQ(r.points[0].status, "failed");
  EXPECT_NE(r.points[0].reason.find("w0 must be > 0"), std::string::npos) << r.points[0].reason;
  EXPECT_EQ(r.points[1].status, "complete") << r.points[1].reason;
  const std::string table = testcases::slurp(dir + "/sweep.csv");
  EXPECT_NE(table.find("\n0,0,"), std::string::npos) << table;
  EXPECT_NE(table.find(",failed,\"[cantilever] w0 must be > 0"), std::string::npos) << table;
  EXPECT_TRUE(fs::exists(sim::point_dir(s, 0) + "/metadata.json")); // recorded: not tried again
  EXPECT_EQ(sim::run_sweep(s).resumed, 2u);

  s.point_timeout_s = 1e-9;
  s.dir = dir + "_timeout";
  const sim::SweepResult t = run(s);
  EXPECT_EQ(t.points[1].status, "failed");
  EXPECT_NE(t.points[1].reason.find("--point-timeout"), std::string::npos) << t.points[1].reason;
}

TEST(Sweep, TheCommandResumesAndRefusesAnotherGrid) {
  using testcases::run_afmshell;
  const std::string dir = testcases::scratch_dir("sweep_command");
  const std::string base = "sweep " + std::string(AFM_SOURCE_DIR) +
                           "/cases/definity_fig7.toml --points 4 --integrator odeint --max-deformation 40nm -j2 "
                           "--at 20nm -o " + dir + "/out ";
  std::string out;
  ASSERT_EQ(run_afmshell(base + "--vary kb_hat=5e-4,1e-3", dir, out), 0) << out;
  EXPECT_NE(out.find("kb_hat -> bending_modulus = kb_hat chi R0^2"), std::string::npos) << out;
  const std::string table = testcases::slurp(dir + "/out/sweep.csv");
  EXPECT_NE(table.find("F_at_20nm_N"), std::string::npos) << table;
  ASSERT_EQ(run_afmshell(base + "--vary kb_hat=5e-4,1e-3", dir, out), 0) << out;
  EXPECT_NE(out.find("2 resumed"), std::string::npos) << out;
  EXPECT_EQ(testcases::slurp(dir + "/out/sweep.csv"), table);
  EXPECT_EQ(run_afmshell(base + "--vary kb_hat=5e-4", dir, out), 2);
  EXPECT_NE(out.find("another case or grid"), std::string::npos) << out;
  EXPECT_EQ(run_afmshell(base + "--vary kb_hat=5e-4 --fresh -q", dir, out), 0) << out;
}

} // namespace
} // namespace afm
