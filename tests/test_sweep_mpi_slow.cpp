// `afmshell sweep` under `mpirun -np 2` (issue 14 item 3): the table is the serial run's byte for
// byte, rank 1 prints nothing, and a failure on one rank ends both ranks with the same exit
// code instead of leaving one waiting. Tiny curves (the Definity bubble to 40 nm on 4 points,
// odeint: ~0.2 s each), 4 points; three launches, a few seconds. Skipped, saying why, where
// mpirun is absent or afmshell was built without MPI.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "problems/cli.hpp"

namespace afm {
namespace {
namespace fs = std::filesystem;

std::string find_mpirun() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((d + "/mpirun").c_str(), X_OK) == 0) return d + "/mpirun";
  return "";
}

/// `mpirun -np 2 afmshell ARGS` with its output in `out`; its exit code (124: killed after 120 s).
int run_mpi(const std::string& mpirun, const std::string& args, const std::string& dir, std::string& out) {
  // CI may run as root; containers often lack the ptrace rights of shared-memory single copy.
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  ::setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", 1);
  const std::string log = dir + "/mpi_log.txt";
  const int rc = std::system(("timeout 120 " + mpirun + " --oversubscribe -np 2 " + AFM_BINARY + " " + args + " > " +
                              log + " 2>&1")
                                 .c_str());
  out = testcases::slurp(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

class SweepMpi : public ::testing::Test {
 protected:
  void SetUp() override {
    mpirun = find_mpirun();
    if (mpirun.empty()) GTEST_SKIP() << "mpirun not found in PATH: the MPI sweep is not tested";
    dir = testcases::scratch_dir("sweep_mpi");
  }
  std::string args(const std::string& out) const {
    return "sweep " + std::string(AFM_SOURCE_DIR) +
           "/cases/definity_fig7.toml --points 4 --integrator odeint --max-deformation 40nm -j1 --at 20nm "
           "--vary kb_hat=3e-4,1e-3 --vary PA_hat=0.5,1.1 -o " + out;
  }
  /// Skips where this afmshell refuses a multi-rank launch for want of MPI.
  bool built_without_mpi(int rc, const std::string& out) const {
    return rc == 2 && out.find("built without MPI") != std::string::npos;
  }
  std::string mpirun, dir;
};

TEST_F(SweepMpi, TwoRanksWriteTheSerialTableAndCurves) {
  std::string out;
  ASSERT_EQ(testcases::run_afmshell(args(dir + "/serial") + " -q", dir, out), 0) << out;
  const int rc = run_mpi(mpirun, args(dir + "/mpi") + " -v", dir, out);
  if (built_without_mpi(rc, out)) GTEST_SKIP() << "afmshell was built without MPI (AFM_MPI=OFF or no MPI found): " << out;
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(count(out, "afmshell sweep:"), 1u) << out; // rank 1 prints nothing
  // -v: rank 0 names the points it computed, the even ones; rank 1 computed the odd ones
  EXPECT_EQ(count(out, "  point 0: complete"), 1u) << out;
  EXPECT_EQ(count(out, "  point 2: complete"), 1u) << out;
  EXPECT_EQ(count(out, "  point 1: "), 0u) << out;
  EXPECT_EQ(count(out, "  point 3: "), 0u) << out;
  EXPECT_NE(out.find("2 MPI ranks"), std::string::npos) << out;
  EXPECT_NE(out.find("4 computed"), std::string::npos) << out;

  const std::string serial = testcases::slurp(dir + "/serial/sweep.csv");
  ASSERT_GT(count(serial, "\n"), 4u) << serial;
  EXPECT_EQ(testcases::slurp(dir + "/mpi/sweep.csv"), serial);
  for (const char* p : {"0000", "0001", "0002", "0003"}) {
    const std::string curve = testcases::slurp(dir + "/serial/points/" + p + "/curve.csv");
    EXPECT_GT(curve.size(), 100u) << p;
    EXPECT_EQ(testcases::slurp(dir + "/mpi/points/" + p + "/curve.csv"), curve) << p;
  }
  std::ifstream json(dir + "/mpi/sweep.json");
  const auto timings = nlohmann::json::parse(json).at("timings");
  EXPECT_EQ(timings.at("points_computed").get<int>(), 4); // rank 1's points counted as computed, not resumed
  EXPECT_EQ(timings.at("points_resumed").get<int>(), 0);
  EXPECT_EQ(timings.at("threads").get<int>(), 2);

  // again: every point resumed, the same table
  ASSERT_EQ(run_mpi(mpirun, args(dir + "/mpi"), dir, out), 0) << out;
  EXPECT_NE(out.find("4 resumed"), std::string::npos) << out;
  EXPECT_EQ(testcases::slurp(dir + "/mpi/sweep.csv"), serial);
}

TEST_F(SweepMpi, AFailureOnOneRankEndsBothWithoutATable) {
  // point 1 (rank 1's) cannot get its folder: rank 1's run_sweep throws, rank 0's succeeds
  fs::create_directories(dir + "/broken/points");
  std::ofstream(dir + "/broken/points/0001") << "not a folder\n";
  std::string out;
  const int rc = run_mpi(mpirun, args(dir + "/broken"), dir, out);
  if (built_without_mpi(rc, out)) GTEST_SKIP() << "afmshell was built without MPI (AFM_MPI=OFF or no MPI found): " << out;
  EXPECT_EQ(rc, 2) << out; // not 124: no rank hung
  EXPECT_NE(out.find("afmshell: error: rank 1: "), std::string::npos) << out;
  EXPECT_EQ(out.find("rank 0: "), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/broken/sweep.csv"));
  EXPECT_TRUE(fs::exists(dir + "/broken/points/0000/metadata.json")); // rank 0's points are kept for a rerun
}

} // namespace
} // namespace afm
