// Hardening of the readers and writers (issue 15): bare TOML inf/nan, values that cannot be made
// dimensionless, impossible reaches, unsafe case names, potential "none", snapshots = [], one
// rule set for [run] numbers, no binary or "nan" echoed, no duplicated last row, no .part left.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "io/case_file.hpp"
#include "io/results_writer.hpp"
#include "model/model.hpp"
#include "problems/cli.hpp"

namespace {

using afm::io::parse_case;

const std::string kCase = R"([shell]
radius = "2 um"
youngs_modulus = "30 MPa"
thickness = "20 nm"
[cantilever]
w0 = "1e-4 N/m"
delta_a = "50 nm"
[run]
max_deformation = "400 nm"
)";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string error_of(const std::string& text) {
  try {
    parse_case(text, "cases/h.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

void expect_error(const std::string& text, std::initializer_list<std::string> parts) {
  const std::string what = error_of(text);
  EXPECT_NE(what.find("case file cases/h.toml"), std::string::npos) << what;
  for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << what;
}

} // namespace

TEST(HardeningCase, BareInfAndNanAreRejectedForEveryQuantity) {
  struct Bad { std::string from, to, key; };
  const Bad bads[] = {
      {"radius = \"2 um\"", "radius = inf", "radius"},
      {"radius = \"2 um\"", "radius = nan", "radius"},
      {"max_deformation = \"400 nm\"", "max_deformation = inf", "max_deformation"},
      {"w0 = \"1e-4 N/m\"", "w0 = +inf", "w0"},
      {"delta_a = \"50 nm\"", "delta_a = inf", "delta_a"},
      {"youngs_modulus = \"30 MPa\"", "youngs_modulus = inf", "youngs_modulus"},
      {"thickness = \"20 nm\"", "thickness = -nan", "thickness"},
  };
  for (const Bad& b : bads) expect_error(with(kCase, b.from, b.to), {"[", b.key, "finite"});
  expect_error(kCase + "[fluid]\nambient_pressure = inf\n", {"ambient_pressure", "finite"});
  expect_error(kCase + "[fluid]\npolytropic_exponent = inf\n", {"polytropic_exponent", "finite"});
  expect_error(with(kCase, "thickness = \"20 nm\"", "thickness = \"20 nm\"\nsurface_tension = inf"),
               {"surface_tension", "finite"});
  expect_error(with(kCase, "w0 = \"1e-4 N/m\"\ndelta_a = \"50 nm\"", "potential = \"hamaker\"\nhamaker = -inf"),
               {"hamaker", "finite"});
}

TEST(HardeningCase, ThicknessThatUnderflowsNamesTheKeysTheUserWrote) {
  expect_error(with(kCase, "\"20 nm\"", "\"1e-300 m\""),
               {"[shell]", "youngs_modulus = \"30 MPa\"", "thickness = \"1e-300 m\"", "bending modulus", "eqn 10"});
  expect_error(with(kCase, "\"30 MPa\"", "1e300"), {"youngs_modulus = 1e+300", "<= 1e13 Pa"});
}

TEST(HardeningCase, MaxDeformationMustFitTheGap) {
  expect_error(with(kCase, "\"400 nm\"", "\"10 um\""),
               {"[run] max_deformation = \"10 um\"", "2 radius - thickness = 3.98e-06 m", "(0, 3.98e-06) m"});
  expect_error(with(kCase, "\"400 nm\"", "\"3.98 um\""), {"max_deformation"});
  EXPECT_NO_THROW(parse_case(with(kCase, "\"400 nm\"", "\"3.9 um\""), "x.toml"));
}

TEST(HardeningCase, CaseNameCannotLeaveTheOutputFolder) {
  for (const std::string bad : {"../escape", "a/b", "/abs", "..", ".hidden", "a'b", "a;touch x", "a b"})
    expect_error("[case]\nname = \"" + bad + "\"\n" + kCase, {"[case] name", "must be a folder name"});
  EXPECT_EQ(parse_case("[case]\nname = \"PAH-PSS_fig4.v2+x\"\n" + kCase, "x.toml").name, "PAH-PSS_fig4.v2+x");
}

TEST(HardeningCase, PotentialNoneIsRejectedWithTheReason) {
  const std::string none = with(kCase, "w0 = \"1e-4 N/m\"\ndelta_a = \"50 nm\"", "potential = \"none\"");
  expect_error(none, {"[cantilever] potential = \"none\"", "pass through the shell"});
  expect_error(kCase + "[substrate]\npotential = \"none\"\n", {"[substrate] potential = \"none\""});
}

TEST(HardeningCase, SnapshotsEmptyMeansNoneAbsentMeansFour) {
  EXPECT_TRUE(parse_case(kCase + "snapshots = []\n", "x.toml").run.snapshots.empty());
  EXPECT_EQ(parse_case(kCase, "x.toml").run.snapshots.size(), 4u);
}

TEST(HardeningCase, RunRulesAreOneFunctionForBothRoutes) {
  afm::model::RunSpec run;
  run.points = 1;
  std::string seen;
  try {
    afm::io::check_run(run, [&](std::string_view key) { return "--" + std::string(key) + " 1"; });
  } catch (const std::invalid_argument& e) {
    seen = e.what();
  }
  EXPECT_EQ(seen, "--points 1: must be in 2..100000");
  expect_error(kCase + "points = 1\n", {"[run] points = 1: must be in 2..100000"});
  run.points = 10;
  run.solver = afm::model::SolverKind::Fem;
  run.segments = 3;
  EXPECT_THROW(afm::io::check_run(run, [](std::string_view k) { return std::string(k); }), std::invalid_argument);
  run.segments = 5000;
  EXPECT_NO_THROW(afm::io::check_run(run, [](std::string_view k) { return std::string(k); }));
  expect_error(kCase + "points = 99999999999\n", {"[run] points = 99999999999"});
}

TEST(HardeningCase, BinaryIsNeverEchoedRaw) {
  const std::string what = error_of("[case]\nname = \"a\\u0001\\u001b[2Jb\"\n" + kCase);
  EXPECT_EQ(what.find('\x1b'), std::string::npos);
  EXPECT_NE(what.find("\\x1b"), std::string::npos) << what;
  EXPECT_EQ(afm::io::printable(std::string("a\0b\x7f", 4)), "a\\x00b\\x7f");
}

TEST(HardeningCase, NoNonFiniteNumberSurvivesInAReason) {
  EXPECT_EQ(afm::io::finite_text("scaled residual -nan after 3, F = inf nN"),
            "scaled residual non-finite after 3, F = non-finite nN");
  EXPECT_EQ(afm::io::finite_text("nan(0x8000)"), "non-finite");
  EXPECT_EQ(afm::io::finite_text("finance, inform, nano"), "finance, inform, nano");
}

TEST(HardeningCase, TheSameEquilibriumIsWrittenOnce) {
  const auto c = parse_case(kCase, "x.toml");
  const auto m = afm::model::make_model(c);
  afm::path::ForceCurve curve;
  afm::path::CurvePoint p;
  p.obs.force = 0.1;
  p.delta_c = 0.01;
  curve.points = {p, p};
  p.delta_c = 0.02;
  curve.points.push_back(p);
  const std::string dir = afm::testcases::scratch_dir("hardening_case");
  afm::io::write_curve_csv(dir + "/curve.csv", m, curve);
  const std::string csv = afm::testcases::slurp(dir + "/curve.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv; // header + two rows
}

TEST(HardeningCase, AFailedWriteLeavesNoPartFile) {
  const std::string dir = afm::testcases::scratch_dir("hardening_part");
  std::filesystem::create_directories(dir + "/target_is_a_folder/x");
  EXPECT_THROW(afm::io::write_text_atomically(dir + "/target_is_a_folder", "text"), std::runtime_error);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".part"), std::string::npos) << e.path();
}
