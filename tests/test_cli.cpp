// The command line: bad input gets a clear error naming the key, the value and what is
// allowed; a curve that cannot go on ends with a stated reason and writes no NaN.
#include <gtest/gtest.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>
#include "problems/cli.hpp"

namespace {
std::string tmpdir() { return afm::testcases::scratch_dir("cli"); }
using afm::testcases::slurp;
int run(const std::string& args, std::string& out) { return afm::testcases::run_afmshell(args, tmpdir(), out); }
std::string write_case(const std::string& name, const std::string& body) {
  const std::string p = tmpdir() + "/" + name + ".toml";
  std::ofstream(p) << body;
  return p;
}
const char* kGood = R"([shell]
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
)";
} // namespace

TEST(Cli, HelpDescribesTheCurveCommand) {
  std::string out;
  EXPECT_EQ(run("curve --help", out), 0);
  EXPECT_NE(out.find("--out"), std::string::npos);
  EXPECT_NE(out.find("max_deformation"), std::string::npos);
}

TEST(Cli, BadCaseFilesNameKeyValueAndAllowed) {
  struct Bad { std::string from, to, key, value; };
  const Bad bads[] = {
      {"radius = \"2.1 um\"\n", "", "radius", "missing"},
      {"\"0.19 N/m\"", "\"-0.19 N/m\"", "area_dilatation_modulus", "-0.19"},
      {"\"neo-hookean\"", "\"neo-hokean\"", "law", "neo-hokean"},
      {"\"2.1 um\"", "\"2.1 furlongs\"", "radius", "furlongs"},
  };
  for (const Bad& b : bads) {
    std::string body = kGood;
    body.replace(body.find(b.from), b.from.size(), b.to);
    std::string out;
    const int rc = run("curve " + write_case("bad", body) + " --out " + tmpdir() + "/bad --no-plot", out);
    EXPECT_EQ(rc, 2) << out;
    EXPECT_NE(out.find(b.key), std::string::npos) << out;
    EXPECT_NE(out.find(b.value), std::string::npos) << out;
  }
}

TEST(Cli, UnknownSolverOptionIsRejected) {
  std::string out;
  EXPECT_NE(run("curve " + write_case("good", kGood) + " --solver magic --no-plot", out), 0);
  EXPECT_NE(out.find("shooting"), std::string::npos) << out;
}

TEST(Cli, GoodCaseWritesFiniteCurve) {
  std::string out;
  const std::string dir = tmpdir() + "/good";
  ASSERT_EQ(run("curve " + write_case("good", kGood) + " --out " + dir + " --no-plot", out), 0) << out;
  const std::string csv = slurp(dir + "/curve.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_NE(csv.find("z_cs_m,delta_c_m,force_N,force_equator_N"), std::string::npos);
  const auto meta = nlohmann::json::parse(slurp(dir + "/metadata.json"));
  EXPECT_EQ(meta["status"], "complete");
  EXPECT_NEAR(meta["dimensionless_groups"]["kb_hat"].get<double>(), 5.8e-16 / (0.19 * 2.1e-6 * 2.1e-6), 1e-12);
  EXPECT_TRUE(meta["buckling"].is_null());
}

// The approach branch of an adhesive case (the film's pull before the zero-force point) is
// written beside the contact branch: Delta_C < 0, increasing towards contact, F <= 0.
TEST(Cli, AdhesiveCaseWritesItsApproachBranch) {
  std::string out;
  const std::string dir = tmpdir() + "/approach";
  ASSERT_EQ(run("curve " + write_case("approach", kGood) + " --out " + dir + " --no-plot -q", out), 0) << out;
  std::istringstream csv(slurp(dir + "/approach.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("z_cs_m,delta_c_m,force_N,", 0), 0u) << line;
  int rows = 0;
  double previous = -1e300;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    std::string z, d, f;
    std::getline(row, z, ','), std::getline(row, d, ','), std::getline(row, f, ',');
    const double delta = std::stod(d), force = std::stod(f);
    EXPECT_LT(delta, 0.0) << line;
    EXPECT_GT(delta, previous) << line;
    EXPECT_LE(force, 0.0) << line;
    previous = delta, ++rows;
  }
  EXPECT_GE(rows, 3);
}

TEST(Cli, FailingCurveEndsWithAReasonAndNoNaN) {
  // Two equal segments cannot hold a thin shell's bending layers: the solve fails at once.
  std::string body = kGood;
  body.replace(body.find("points = 5"), 10, "points = 5\nsegments = 2\ntolerance = 1e-3");
  body.replace(body.find("\"5.8e-16 N*m\""), 13, "\"5.8e-20 N*m\"");
  std::string out;
  const std::string dir = tmpdir() + "/fail";
  const int rc = run("curve " + write_case("fail", body) + " --out " + dir + " --no-plot", out);
  EXPECT_EQ(rc, 3) << out;
  const auto meta = nlohmann::json::parse(slurp(dir + "/metadata.json"));
  EXPECT_EQ(meta["status"], "stopped");
  EXPECT_FALSE(meta["reason"].get<std::string>().empty());
  EXPECT_EQ(slurp(dir + "/curve.csv").find("nan"), std::string::npos);
}

TEST(Cli, DerivativeKeysAreCheckedBeforeAnySolve) {
  const std::string c = write_case("deriv", kGood);
  const std::string out_dir = tmpdir() + "/deriv_out";
  std::string out;
  EXPECT_EQ(run("curve " + c + " --no-plot --derivatives young --out " + out_dir, out), 2);
  EXPECT_NE(out.find("unknown key young; allowed: radius, youngs_modulus"), std::string::npos) << out;
  EXPECT_EQ(run("curve " + c + " --no-plot --derivatives youngs_modulus --out " + out_dir, out), 2);
  EXPECT_NE(out.find("lipid"), std::string::npos) << out;
  EXPECT_EQ(run("curve " + c + " --no-plot --derivatives bending_modulus, --out " + out_dir, out), 2);
  EXPECT_NE(out.find("empty key"), std::string::npos) << out;
  EXPECT_EQ(run("curve " + c + " --no-plot --derivatives w0,w0 --out " + out_dir, out), 2);
  EXPECT_NE(out.find("given twice"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(out_dir + "/curve.csv"));
}

TEST(Cli, DerivativeColumnsFollowTheCurveColumns) {
  const std::string c = write_case("deriv_ok", kGood);
  const std::string out_dir = tmpdir() + "/deriv_ok_out";
  std::string out;
  ASSERT_EQ(run("curve " + c + " --no-plot -q --derivatives bending_modulus,w0 --out " + out_dir, out), 0) << out;
  const std::string csv = slurp(out_dir + "/curve.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",ring_contact,solve_flags,dF_dbending_modulus,dF_dw0"), std::string::npos) << header;
  // A stiffer bending modulus pushes back harder: dF/dkb > 0 at the last point.
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  const double dkb = std::stod(last.substr(0, last.rfind(',')).substr(last.substr(0, last.rfind(',')).rfind(',') + 1));
  EXPECT_GT(dkb, 0.0) << last;
}
