// The command line's promise (issue 15, docs/robustness.md): exit codes 0/2/3/4 only, no shell
// sees a file name, overrides checked like the case file, outputs never half-written or stale.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <nlohmann/json.hpp>

#include "problems/cli.hpp"

namespace {

namespace fs = std::filesystem;
using afm::testcases::slurp;

std::string dir() { return afm::testcases::scratch_dir("hardening_cli"); }

/// Runs afmshell with `args`; the combined output in `out`, the exit code returned.
int run(const std::string& args, std::string& out) { return afm::testcases::run_afmshell(args, dir(), out); }

const char* kGood = R"([shell]
radius = "2.1 um"
area_dilatation_modulus = "0.19 N/m"
bending_modulus = "5.8e-16 N*m"
[cantilever]
w0 = "1e-4 N/m"
delta_a = "50 nm"
[run]
max_deformation = "20 nm"
points = 4
)";

std::string write_case(const std::string& name, const std::string& body) {
  const std::string p = dir() + "/" + name + ".toml";
  std::ofstream(p) << body;
  return p;
}

std::string good() { return write_case("good", kGood); }

/// The good case made to stop at once: two segments cannot hold a thin shell's bending layers.
std::string stopping() {
  std::string body = kGood;
  body.replace(body.find("points = 4"), 10, "points = 4\nsegments = 2\ntolerance = 1e-3");
  body.replace(body.find("\"5.8e-16 N*m\""), 13, "\"5.8e-20 N*m\"");
  return write_case("stopping", body);
}

bool has_staging_folder(const fs::path& parent) {
  for (const auto& e : fs::directory_iterator(parent))
    if (e.path().filename().string().find(".partial-") != std::string::npos) return true;
  return false;
}

} // namespace

TEST(HardeningCli, NoShellSeesTheOutputFolderName) {
  const fs::path parent = fs::path(dir()) / "inject";
  fs::create_directories(parent);
  const fs::path written = parent / "a';touch INJECTED;'b";
  std::string out;
  // one single-quoted word for the test's own shell: '\'' is a quote inside it
  const int rc = run("curve " + good() + " --out '" + parent.string() + "/a'\\'';touch INJECTED;'\\''b'", out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_FALSE(fs::exists(fs::current_path() / "INJECTED")) << "the plot command ran a shell";
  EXPECT_FALSE(fs::exists(parent / "INJECTED"));
  EXPECT_TRUE(fs::exists(written / "metadata.json")) << out;
  const bool plotted = out.find("plot: ") != std::string::npos && fs::exists(written / "curve.png");
  const bool said_why = out.find("plot failed") != std::string::npos;
  EXPECT_TRUE(plotted || said_why) << out;
}

TEST(HardeningCli, UsageErrorsExitTwoAndHelpZero) {
  std::string out;
  EXPECT_EQ(run("", out), 2) << out;                                  // CLI11: 106
  EXPECT_EQ(run("curve", out), 2) << out;                             // 106
  EXPECT_EQ(run("curve /nonexistent/case.toml", out), 2) << out;      // 105
  EXPECT_EQ(run("curve " + good() + " --bogus", out), 2) << out;      // 109
  EXPECT_EQ(run("curve " + good() + " --points x", out), 2) << out;   // was 104
  EXPECT_NE(out.find("--points x"), std::string::npos) << out;
  EXPECT_EQ(run("crosscheck " + good() + " --tolerance 7", out), 2) << out; // 105
  EXPECT_EQ(run("frobnicate", out), 2) << out;
  EXPECT_EQ(run("--help", out), 0) << out;
  EXPECT_EQ(run("curve --help", out), 0) << out;
}

TEST(HardeningCli, OverridesGoThroughTheCaseFileRules) {
  struct Bad { std::string args, message; };
  const Bad bads[] = {
      {"--points 1", "--points 1: must be in 2..100000"},
      {"--points -3", "--points -3: must be in 2..100000"},
      {"--tolerance 0.5", "--tolerance 0.5: must be in (0, 1e-2]"},
      {"--tolerance -1", "--tolerance -1: must be in (0, 1e-2]"},
      {"--tolerance nan", "--tolerance nan: must be a finite number"},
      {"--segments 1", "--segments 1: must be 0 (automatic) or in 2..2000"},
      {"--segments -1", "--segments -1"},
      {"--solver fem --elements 3", "--elements 3: must be 0 (the default 400) or in 4..20000"},
      {"--elements 40", "--elements 40: applies to the FEM only"},
      {"--solver magic", "--solver magic: allowed: shooting, fem"},
      {"--integrator rk4", "--integrator rk4: allowed: cvodes, odeint"},
  };
  for (const Bad& b : bads) {
    std::string out;
    EXPECT_EQ(run("curve " + good() + " --no-plot --out " + dir() + "/ov " + b.args, out), 2) << b.args << "\n" << out;
    EXPECT_NE(out.find(b.message), std::string::npos) << out;
  }
  EXPECT_FALSE(fs::exists(dir() + "/ov"));
}

TEST(HardeningCli, FemMeshTooCoarseForTheBendingLengthIsRefused) {
  std::string out;
  EXPECT_EQ(run("curve " + good() + " --no-plot --out " + dir() + "/fem4 --solver fem --elements 4", out), 2) << out;
  EXPECT_NE(out.find("bending length"), std::string::npos) << out;
  EXPECT_NE(out.find("too coarse"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir() + "/fem4"));
  // 16 elements resolve it to about 1% (0.7% measured): a warning with the estimate, exit 0
  EXPECT_EQ(run("curve " + good() + " --no-plot --out " + dir() + "/fem16 --solver fem --elements 16", out), 0) << out;
  EXPECT_NE(out.find("warning: --elements 16"), std::string::npos) << out;
  EXPECT_NE(out.find("up to about 1%"), std::string::npos) << out;
}

TEST(HardeningCli, QuietStillSaysWhyTheCurveStopped) {
  std::string out;
  EXPECT_EQ(run("curve " + stopping() + " --no-plot -q --out " + dir() + "/quiet", out), 3) << out;
  EXPECT_NE(out.find("stopped: "), std::string::npos) << out;
  const auto meta = nlohmann::json::parse(slurp(dir() + "/quiet/metadata.json"));
  EXPECT_NE(out.find(meta["reason"].get<std::string>().substr(0, 20)), std::string::npos) << out;
  EXPECT_EQ(slurp(dir() + "/quiet/metadata.json").find("nan"), std::string::npos);
}

TEST(HardeningCli, ARerunReplacesWhatTheRunOwnsAndNothingElse) {
  const std::string out_dir = dir() + "/rerun";
  fs::create_directories(out_dir + "/shapes");
  fs::create_directories(out_dir + "/crosscheck");
  std::ofstream(out_dir + "/shapes/shape_999nm.csv") << "stale\n";
  std::ofstream(out_dir + "/crosscheck/crosscheck.json") << "{}\n";
  std::ofstream(out_dir + "/curve.png") << "stale\n";
  std::string out;
  ASSERT_EQ(run("curve " + good() + " --no-plot --out " + out_dir + " --points 3", out), 0) << out;
  EXPECT_FALSE(fs::exists(out_dir + "/shapes/shape_999nm.csv"));
  EXPECT_FALSE(fs::exists(out_dir + "/curve.png")); // a stale plot of another run
  EXPECT_TRUE(fs::exists(out_dir + "/crosscheck/crosscheck.json")); // not the curve's
  EXPECT_TRUE(fs::exists(out_dir + "/shapes/shape_20nm.csv"));
  EXPECT_TRUE(fs::exists(out_dir + "/metadata.json"));
  EXPECT_FALSE(has_staging_folder(dir()));
}

TEST(HardeningCli, BadInputLeavesThePreviousRunUntouched) {
  const std::string out_dir = dir() + "/keep";
  std::string out;
  ASSERT_EQ(run("curve " + good() + " --no-plot --out " + out_dir + " --points 3", out), 0) << out;
  const std::string before = slurp(out_dir + "/metadata.json");
  EXPECT_EQ(run("curve " + good() + " --no-plot --out " + out_dir + " --points 1", out), 2) << out;
  EXPECT_EQ(slurp(out_dir + "/metadata.json"), before);
  EXPECT_FALSE(has_staging_folder(dir()));
}

TEST(HardeningCli, StagingFoldersOfKilledRunsAreRemoved) {
  const std::string out_dir = dir() + "/killed";
  const std::string stale = dir() + "/.killed.partial-999999999"; // no such process
  fs::create_directories(stale + "/shapes");
  std::string out;
  ASSERT_EQ(run("curve " + good() + " --no-plot --out " + out_dir + " --points 3", out), 0) << out;
  EXPECT_FALSE(fs::exists(stale));
}

TEST(HardeningCli, ImpossibleReachIsRejectedBeforeAnySolve) {
  std::string body = kGood;
  body.replace(body.find("\"20 nm\""), 7, "\"10 um\"");
  std::string out;
  EXPECT_EQ(run("curve " + write_case("reach", body) + " --no-plot --out " + dir() + "/reach", out), 2) << out;
  EXPECT_NE(out.find("max_deformation = \"10 um\""), std::string::npos) << out;
  EXPECT_NE(out.find("2 radius = 4.2e-06 m"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir() + "/reach"));
}

TEST(HardeningCli, ASolveThatMakesNoProgressEndsTheRunWithExitThree) {
  // 3 um of a 4.2 um bubble: possible, but one solve after the zero-force point made no progress
  // for minutes (issue 15, item 2). The bound ends it; should the solver get there, it may finish.
  std::string body = kGood;
  body.replace(body.find("\"20 nm\""), 7, "\"3 um\"");
  std::string out;
  const std::string out_dir = dir() + "/stall";
  const int rc = run("curve " + write_case("stall", body) + " --no-plot --solve-timeout 2 --out " + out_dir, out);
  EXPECT_TRUE(rc == 3 || rc == 0) << out;
  if (rc == 3) EXPECT_NE(out.find("stopped"), std::string::npos) << out;
  EXPECT_EQ(fs::exists(out_dir), fs::exists(out_dir + "/metadata.json")); // whole or absent
  EXPECT_FALSE(has_staging_folder(dir()));
}

TEST(HardeningCli, CrosscheckWithoutContactIsASolverOutcome) {
  const std::string csv = dir() + "/ext.csv";
  std::ofstream(csv) << "Deformation (nm),Force (nN)\n5,0.08\n10,0.16\n";
  std::string out;
  EXPECT_EQ(run("crosscheck " + stopping() + " --against " + csv + " --out " + dir() + "/xc", out), 3) << out;
  EXPECT_NE(out.find("stopped"), std::string::npos) << out;
}

TEST(HardeningCli, CsvHeaderWithByteOrderMarkIsReadAndBinaryIsNotEchoed) {
  const std::string bom = dir() + "/bom.csv";
  std::ofstream(bom) << "\xEF\xBB\xBF" << "Deformation (nm),Force (nN)\n5,0.0811\n10,0.1609\n15,0.2410\n";
  std::string out;
  const int rc = run("crosscheck " + good() + " --against " + bom + " --out " + dir() + "/xbom", out);
  EXPECT_TRUE(rc == 0 || rc == 4) << out;
  EXPECT_EQ(out.find("cannot identify"), std::string::npos) << out;
  const std::string bin = dir() + "/bin.csv";
  std::ofstream(bin) << "\x01\x02\x1b[2J,\x7f\n1,2\n";
  EXPECT_EQ(run("crosscheck " + good() + " --against " + bin + " --out " + dir() + "/xbin", out), 2) << out;
  EXPECT_EQ(out.find('\x1b'), std::string::npos);
  EXPECT_NE(out.find("\\x1b"), std::string::npos) << out;
}

TEST(HardeningCli, EmptySnapshotsWriteNoShapes) {
  std::string body = kGood;
  body += "snapshots = []\n";
  std::string out;
  const std::string out_dir = dir() + "/nosnap";
  ASSERT_EQ(run("curve " + write_case("nosnap", body) + " --no-plot --out " + out_dir, out), 0) << out;
  EXPECT_TRUE(fs::is_empty(out_dir + "/shapes"));
}

TEST(HardeningCli, CrosscheckRefusesACoarseMeshBeforeTracingAnything) {
  std::string out;
  EXPECT_EQ(run("crosscheck " + good() + " --elements 4 --out " + dir() + "/xc4", out), 2) << out;
  EXPECT_NE(out.find("--elements 4"), std::string::npos) << out;
  EXPECT_EQ(out.find("shooting ("), std::string::npos) << "traced before refusing:\n" << out;
}
