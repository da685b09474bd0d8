// Shooting against the spline FEM through `afmshell crosscheck` (issue 4, "what it must show"):
// forces within 0.5 % of the largest force over the whole curve and the same buckling point
// (within one comparison step), every sample solved exactly (no interpolation fallback).
//  - PAH/PSS (Fig. 4): the thin polymer shell that buckles; the case as it is, 12 points.
//  - biSphere, Table 1b: buckles at ~63 nm; 12 points to 120 nm (the case runs to 200 nm; the
//    truncation keeps the test fast and still covers 55 nm of the post-buckling branch), with
//    the Odeint integrator (the CVODES curve is the same to ~1e-6, ConsistencyCurve tests).
//  - MF capsule, Fig. 11 (both parameter sets): liquid-filled, no buckling; the whole curve to
//    Delta_C/D0 = 0.2 (1760 nm) with 10 points (until the potential's floor moved from 0.15 to
//    0.03 deltaA both solvers stopped at ~77 nm, and this test stopped at 70 nm).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("afm_xc_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// cases/<stem>.toml with the [run] lines that start with the given keys replaced.
fs::path case_with(const fs::path& dir, const std::string& stem, const std::map<std::string, std::string>& run) {
  std::ifstream in(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    for (const auto& [key, text] : run)
      if (line.rfind(key, 0) == 0) line = text;
    out << line << "\n";
  }
  const fs::path p = dir / (stem + ".toml");
  std::ofstream(p) << out.str();
  return p;
}

/// Runs the crosscheck, returns its JSON (the exit code must be 0: agreement).
nlohmann::json crosscheck(const fs::path& toml, const fs::path& dir, const std::string& extra = "") {
  const std::string cmd = std::string(AFM_BINARY) + " crosscheck '" + toml.string() + "' " + extra + " --out '" +
                          (dir / "out").string() + "' > '" + (dir / "stdout.txt").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream so(dir / "stdout.txt");
  std::stringstream text;
  text << so.rdbuf();
  std::printf("%s", text.str().c_str());
  EXPECT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  std::ifstream f(dir / "out" / "crosscheck.json");
  EXPECT_TRUE(f.good());
  if (!f.good()) return {};
  return nlohmann::json::parse(f);
}

void expect_agreement(const nlohmann::json& j) {
  ASSERT_FALSE(j.is_null());
  EXPECT_TRUE(j["agree"].get<bool>());
  EXPECT_LT(j["max_dF_rel"].get<double>(), 5e-3);
  EXPECT_GT(j["max_dF_rel"].get<double>(), 0.0); // two discretisations, never identical
  EXPECT_EQ(j["interpolated_points"].get<int>(), 0);
  EXPECT_TRUE(j["run"]["complete"]["shooting"].get<bool>());
  EXPECT_TRUE(j["run"]["complete"]["fem"].get<bool>());
}
} // namespace

TEST(CrosscheckCurve, ShootingAndFemAgreeOnPAHPSS) {
  const auto dir = scratch("pahpss");
  const auto j = crosscheck(fs::path(AFM_SOURCE_DIR) / "cases/pahpss_fig4.toml", dir, "--points 12");
  expect_agreement(j);
  ASSERT_FALSE(j["buckling"]["difference_m"].is_null());
  const double db = std::abs(j["buckling"]["difference_m"].get<double>());
  EXPECT_LT(db, 300e-9 / 12); // within one comparison step of 25 nm
  std::printf("PAH/PSS shooting vs FEM: max |dF| / F_max = %.2e, buckling points differ by %.3g nm\n",
              j["max_dF_rel"].get<double>(), db * 1e9);
  fs::remove_all(dir);
}

TEST(CrosscheckCurve, ShootingAndFemAgreeOnBiSphereTable1b) {
  const auto dir = scratch("bisphere");
  const auto toml = case_with(dir, "bisphere_table1b",
                              {{"max_deformation", "max_deformation = \"120 nm\""},
                               {"points", "points = 12\nintegrator = \"odeint\""}});
  const auto j = crosscheck(toml, dir);
  expect_agreement(j);
  // the buckling point of Table 1b (~66 nm in the paper) is inside the compared range
  ASSERT_FALSE(j["buckling"]["a_delta_c_m"].is_null());
  const double bs = j["buckling"]["a_delta_c_m"].get<double>();
  EXPECT_GT(bs, 40e-9);
  EXPECT_LT(bs, 90e-9);
  ASSERT_FALSE(j["buckling"]["difference_m"].is_null());
  const double db = std::abs(j["buckling"]["difference_m"].get<double>());
  EXPECT_LT(db, 120e-9 / 12); // within one comparison step of 10 nm
  std::printf("biSphere 1b shooting vs FEM: max |dF| / F_max = %.2e, buckling at %.2f nm, difference %.3g nm\n",
              j["max_dF_rel"].get<double>(), bs * 1e9, db * 1e9);
  fs::remove_all(dir);
}

/// MF capsule of Fig. 11 over the case's whole range (Delta_C/D0 = 0.2, 1760 nm), 10 points.
void mf_whole_curve(const char* stem) {
  const auto dir = scratch(stem);
  const auto toml = case_with(dir, stem, {{"points", "points = 10\nintegrator = \"odeint\""}});
  const auto j = crosscheck(toml, dir);
  expect_agreement(j);
  // neither buckles (a thick liquid-filled capsule); both must say so
  EXPECT_TRUE(j["buckling"]["a_delta_c_m"].is_null());
  EXPECT_TRUE(j["buckling"]["b_delta_c_m"].is_null());
  std::printf("%s to Delta_C/D0 = 0.2: shooting vs FEM max |dF| / F_max = %.2e\n", stem, j["max_dF_rel"].get<double>());
  fs::remove_all(dir);
}

TEST(CrosscheckCurve, ShootingAndFemAgreeOnTheMercadeCapsule) { mf_whole_curve("mf_fig11_mercade"); }
TEST(CrosscheckCurve, ShootingAndFemAgreeOnTheEqn17Capsule) { mf_whole_curve("mf_fig11_eqn17"); }

// Issue 9 item 7: each solver's parameter derivatives from its own residual agree (the two
// share the laws and potentials, not the discretisation).
TEST(CrosscheckCurve, ShootingAndFemDerivativesAgreeOnDefinity) {
  const auto dir = scratch("derivatives");
  const auto j = crosscheck(fs::path(AFM_SOURCE_DIR) / "cases/definity_fig7.toml", dir,
                            "--points 20 --derivatives area_dilatation_modulus,bending_modulus,w0");
  ASSERT_FALSE(j.is_null());
  for (const char* key : {"area_dilatation_modulus", "bending_modulus", "w0"}) {
    const auto& d = j["derivatives"][key];
    ASSERT_TRUE(d.is_object()) << key;
    EXPECT_LT(d["relative"].get<double>(), 1e-3) << key; // measured 7.6e-7, 2.8e-6, 3.6e-5
    EXPECT_GT(d["max_abs_N_per_unit"].get<double>(), 0.0) << key;
    std::printf("Definity dF/d%s: shooting vs FEM %.2e of its largest value\n", key, d["relative"].get<double>());
  }
  fs::remove_all(dir);
}
