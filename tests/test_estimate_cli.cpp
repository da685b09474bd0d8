// `afmshell estimate`: estimate.json's output contract (issue 11 item 7) on a written
// two-column CSV made of eqn (17a), and the exit codes 0 / 2 / 3.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "model/asymptotes.hpp"
#include "model/model.hpp"
#include "problems/cli.hpp"

namespace {

using afm::testcases::run_afmshell;
using afm::testcases::scratch_dir;
using afm::testcases::slurp;
namespace as = afm::model::asymptotes;

const std::string kCase = std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml";

/// Eqn (17a) for Definity's printed chi, kb, R0 at P_A = 1 atm, in nm and nN, 60 rows.
std::string write_17a_csv(const std::string& dir) {
  const double R0 = 2.1e-6, chi = 0.19, kb = 5.8e-16, kb_hat = kb / (chi * R0 * R0), P0_hat = 101325 * R0 / chi;
  const std::string path = dir + "/definity_17a.csv";
  std::ofstream f(path);
  f << "# eqn (17a), Definity's printed parameters\nDelta_C (nm),F (nN)\n";
  for (int i = 1; i <= 60; ++i) {
    const double dc = 400e-9 * i / 60;
    f << dc * 1e9 << "," << chi * R0 * as::reissner_cubic_17a(kb_hat, P0_hat, 0.5 * dc / R0) * 1e9 << "\n";
  }
  return path;
}

TEST(EstimateCli, WritesTheContract) {
  const std::string dir = scratch_dir("estimate_cli"), out = dir + "/est";
  const std::string csv = write_17a_csv(dir);
  std::string log;
  ASSERT_EQ(run_afmshell("estimate " + csv + " --case " + kCase + " --out " + out, dir, log), 0) << log;
  EXPECT_NE(log.find("area_dilatation_modulus"), std::string::npos) << log;
  const auto j = nlohmann::json::parse(slurp(out + "/estimate.json"));
  EXPECT_EQ(j["route"], "reissner+cubic");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["reason"], "");
  ASSERT_EQ(j["range_m"].size(), 2u);
  EXPECT_NEAR(j["range_m"][1].get<double>(), 400e-9, 1e-12);
  EXPECT_GT(j["r2"].get<double>(), 0.999999);
  EXPECT_NEAR(j["area_dilatation_modulus"]["value"].get<double>(), 0.19, 1e-5 * 0.19);
  EXPECT_NEAR(j["bending_modulus"]["value"].get<double>(), 5.8e-16, 1e-5 * 5.8e-16);
  EXPECT_TRUE(j["area_dilatation_modulus"]["stderr"].is_number());
  EXPECT_EQ(j["fits"][0]["law"], "17a");
  EXPECT_TRUE(j["fits"][0]["parameters"]["cubic_N_per_m3"]["value"].is_number());
  EXPECT_NEAR(j["groups"]["kb_hat"].get<double>(), 5.8e-16 / (0.19 * 2.1e-6 * 2.1e-6), 1e-8);
  EXPECT_EQ(j["data"]["kind"], "deformation-csv");
  EXPECT_EQ(j["data"]["rows"], 60);
}

TEST(EstimateCli, RouteTheDataCannotCarryIsExitCode3WithTheReason) {
  const std::string dir = scratch_dir("estimate_cli3"), out = dir + "/est";
  const std::string csv = write_17a_csv(dir);
  std::string log;
  // The polymer form of PAH/PSS on a curve without a buckling point.
  const std::string pah = std::string(AFM_SOURCE_DIR) + "/cases/pahpss_fig4.toml";
  ASSERT_EQ(run_afmshell("estimate " + csv + " --case " + pah + " --route reissner+buckling --out " + out, dir, log), 3) << log;
  EXPECT_NE(log.find("no buckling point"), std::string::npos) << log;
  const auto j = nlohmann::json::parse(slurp(out + "/estimate.json"));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["reason"].get<std::string>().find("no buckling point"), std::string::npos);
  EXPECT_FALSE(j.contains("youngs_modulus"));
}

TEST(EstimateCli, BadInputIsExitCode2AndWritesNothing) {
  const std::string dir = scratch_dir("estimate_cli2");
  const std::string csv = write_17a_csv(dir);
  std::string log;
  EXPECT_EQ(run_afmshell("estimate " + csv + " --case " + kCase + " --route hertz --out " + dir + "/a", dir, log), 2);
  EXPECT_NE(log.find("allowed: auto, reissner"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir + "/a/estimate.json"));
  EXPECT_EQ(run_afmshell("estimate " + csv + " --case " + kCase + " --route reissner+pogorelov --out " + dir + "/b", dir, log), 2);
  EXPECT_NE(log.find("polymer form"), std::string::npos) << log;
  EXPECT_EQ(run_afmshell("estimate " + dir + "/missing.csv --case " + kCase + " --out " + dir + "/c", dir, log), 2);
  EXPECT_NE(log.find("missing.csv"), std::string::npos) << log;
  EXPECT_EQ(run_afmshell("estimate " + csv + " --case " + kCase + " --spring-constant -1 --out " + dir + "/d", dir, log), 2);
  EXPECT_NE(log.find("--spring-constant"), std::string::npos) << log;
}

} // namespace
