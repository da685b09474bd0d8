// Case files (io/case_file.hpp): every key read into model::Case in SI, every bad input
// rejected with a message naming the key and the value, and every cases/*.toml valid and
// faithful to the dimensionless groups the paper prints.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/case_file.hpp"

namespace {

using afm::io::parse_case;
using afm::io::read_case;
using afm::model::Case;

/// The smallest valid case: a polymer shell between two flat attractive-repulsive walls.
const std::string kMinimal = R"(
[shell]
radius = "2 um"
youngs_modulus = "30 MPa"
thickness = "20 nm"

[cantilever]
w0 = "1e-4 N/m"
delta_a = "50 nm"

[run]
max_deformation = "400 nm"
)";

/// `text` with its one occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: \"" << from << "\" is not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The message parse_case throws for `text`; fails the test when it does not throw.
std::string error_of(const std::string& text) {
  try {
    parse_case(text, "cases/x.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "parsed without an error:\n" << text;
  return "";
}

/// Expects parse_case to throw a message that contains every one of `parts`.
void expect_error(const std::string& text, std::initializer_list<std::string> parts) {
  const std::string what = error_of(text);
  EXPECT_NE(what.find("case file cases/x.toml"), std::string::npos) << what;
  for (const std::string& part : parts) EXPECT_NE(what.find(part), std::string::npos) << what;
}

/// Expects `got` to equal `expected` element by element, up to rounding.
void expect_lengths(const std::vector<double>& got, const std::vector<double>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_DOUBLE_EQ(got[i], expected[i]) << "at " << i;
}

// ---------------------------------------------------------------------------------------
// What is read

TEST(CaseFile, ReadsEveryKeyInSI) {
  const Case c = parse_case(R"(
[case]
name = "full"
[shell]
radius = "2.1 um"
law = "mooney-rivlin"
mooney_rivlin_b = 0.5
area_dilatation_modulus = "190 mN/m"
bending_modulus = "5.8e-16 N*m"
poisson_ratio = 0.45
surface_tension = "20 mN/m"
[fluid]
kind = "gas"
polytropic_exponent = 1.4
ambient_pressure = "101.325 kPa"
[cantilever]
shape = "sphere"
tip_radius = "20 um"
potential = "attractive-repulsive"
w0 = "1e-4 N/m"
delta_a = "50 nm"
[substrate]
shape = "flat"
potential = "hamaker"
hamaker = "-1e-10 J"
[run]
max_deformation = "400 nm"
max_force = "50 nN"
points = 250
solver = "fem"
integrator = "odeint"
tolerance = 1e-6
segments = 64
snapshots = ["77 nm", 2e-7, "400 nm"]
)",
                            "cases/full.toml");
  EXPECT_EQ(c.name, "full");
  EXPECT_EQ(c.source, "cases/full.toml");
  EXPECT_DOUBLE_EQ(c.shell.radius, 2.1e-6);
  EXPECT_EQ(c.shell.law, afm::model::LawKind::MooneyRivlin);
  EXPECT_DOUBLE_EQ(c.shell.mooney_rivlin_b, 0.5);
  EXPECT_DOUBLE_EQ(c.shell.area_dilatation_modulus.value(), 0.19);
  EXPECT_DOUBLE_EQ(c.shell.bending_modulus.value(), 5.8e-16);
  EXPECT_FALSE(c.shell.youngs_modulus);
  EXPECT_FALSE(c.shell.thickness);
  EXPECT_DOUBLE_EQ(c.shell.poisson_ratio, 0.45);
  EXPECT_DOUBLE_EQ(c.shell.surface_tension, 0.02);
  EXPECT_EQ(c.fluid.kind, afm::model::FluidKind::Gas);
  EXPECT_DOUBLE_EQ(c.fluid.polytropic_exponent, 1.4);
  EXPECT_DOUBLE_EQ(c.fluid.ambient_pressure, 101325.0);
  EXPECT_EQ(c.cantilever.shape, afm::model::WallShape::Sphere);
  EXPECT_DOUBLE_EQ(c.cantilever.tip_radius, 2e-5);
  EXPECT_EQ(c.cantilever.potential, afm::model::PotentialKind::AttractiveRepulsive);
  EXPECT_DOUBLE_EQ(c.cantilever.w0, 1e-4);
  EXPECT_DOUBLE_EQ(c.cantilever.delta_a, 5e-8);
  EXPECT_EQ(c.substrate.shape, afm::model::WallShape::Flat);
  EXPECT_EQ(c.substrate.potential, afm::model::PotentialKind::Hamaker);
  EXPECT_DOUBLE_EQ(c.substrate.hamaker, -1e-10);
  EXPECT_DOUBLE_EQ(c.run.max_deformation, 4e-7);
  EXPECT_DOUBLE_EQ(c.run.max_force.value(), 5e-8);
  EXPECT_EQ(c.run.points, 250);
  EXPECT_EQ(c.run.solver, afm::model::SolverKind::Fem);
  EXPECT_EQ(c.run.integrator, "odeint");
  EXPECT_DOUBLE_EQ(c.run.tolerance, 1e-6);
  EXPECT_EQ(c.run.segments, 64);
  expect_lengths(c.run.snapshots, {77e-9, 2e-7, 400e-9});
}

TEST(CaseFile, DefaultsAreThoseOfCaseHpp) {
  const Case c = parse_case(kMinimal, "some/dir/minimal.toml");
  const Case defaults;
  EXPECT_EQ(c.name, "minimal");
  EXPECT_EQ(c.shell.law, afm::model::LawKind::NeoHookean);
  EXPECT_DOUBLE_EQ(c.shell.youngs_modulus.value(), 3e7);
  EXPECT_DOUBLE_EQ(c.shell.thickness.value(), 2e-8);
  EXPECT_DOUBLE_EQ(c.shell.poisson_ratio, 0.5);
  EXPECT_DOUBLE_EQ(c.shell.mooney_rivlin_b, 0.0);
  EXPECT_DOUBLE_EQ(c.shell.skalak_c, 1.0);
  EXPECT_DOUBLE_EQ(c.shell.surface_tension, 0.0);
  EXPECT_EQ(c.fluid.kind, afm::model::FluidKind::Gas);
  EXPECT_DOUBLE_EQ(c.fluid.polytropic_exponent, 1.07);
  EXPECT_DOUBLE_EQ(c.fluid.ambient_pressure, 101325.0);
  EXPECT_EQ(c.cantilever.shape, afm::model::WallShape::Flat);
  EXPECT_EQ(c.cantilever.potential, afm::model::PotentialKind::AttractiveRepulsive);
  EXPECT_FALSE(c.run.max_force);
  EXPECT_EQ(c.run.points, 100);
  EXPECT_EQ(c.run.solver, afm::model::SolverKind::Shooting);
  EXPECT_EQ(c.run.integrator, "cvodes");
  EXPECT_DOUBLE_EQ(c.run.tolerance, 1e-8);
  EXPECT_EQ(c.run.segments, 0);
  expect_lengths(c.run.snapshots, {100e-9, 200e-9, 300e-9, 400e-9}); // a quarter of max_deformation apart
  EXPECT_EQ(c.run.points, defaults.run.points);
  EXPECT_DOUBLE_EQ(c.fluid.polytropic_exponent, defaults.fluid.polytropic_exponent);
}

TEST(CaseFile, BareNumbersAreSI) {
  const Case c = parse_case(
      replaced(replaced(kMinimal, "\"2 um\"", "2e-6"), "\"30 MPa\"", "30000000"), "x.toml");
  EXPECT_DOUBLE_EQ(c.shell.radius, 2e-6);
  EXPECT_DOUBLE_EQ(c.shell.youngs_modulus.value(), 3e7);
}

TEST(CaseFile, AbsentSubstrateIsTheCantileverPotentialOnAFlatWall) {
  const Case c = parse_case(replaced(kMinimal, "[cantilever]\n",
                                     "[cantilever]\nshape = \"sphere\"\ntip_radius = \"20 um\"\n"),
                            "x.toml");
  EXPECT_EQ(c.cantilever.shape, afm::model::WallShape::Sphere);
  EXPECT_EQ(c.substrate.shape, afm::model::WallShape::Flat);
  EXPECT_DOUBLE_EQ(c.substrate.tip_radius, 0.0);
  EXPECT_EQ(c.substrate.potential, c.cantilever.potential);
  EXPECT_DOUBLE_EQ(c.substrate.w0, 1e-4);
  EXPECT_DOUBLE_EQ(c.substrate.delta_a, 5e-8);
}

TEST(CaseFile, LiquidAndSkalak) {
  const Case c = parse_case(replaced(kMinimal, "[run]", R"(
[fluid]
kind = "liquid"
[run])") + "",
                            "x.toml");
  EXPECT_EQ(c.fluid.kind, afm::model::FluidKind::Liquid);
  const Case s = parse_case(replaced(kMinimal, "radius = \"2 um\"\n",
                                     "radius = \"2 um\"\nlaw = \"skalak\"\nskalak_c = 10\n"),
                            "x.toml");
  EXPECT_EQ(s.shell.law, afm::model::LawKind::Skalak);
  EXPECT_DOUBLE_EQ(s.shell.skalak_c, 10.0);
}

// ---------------------------------------------------------------------------------------
// What is rejected: each message names the key and the offending value

TEST(CaseFileErrors, MissingRadius) {
  expect_error(replaced(kMinimal, "radius = \"2 um\"\n", ""),
               {"[shell] radius is missing", "a length takes"});
}

TEST(CaseFileErrors, NegativeOrZeroModulus) {
  expect_error(replaced(kMinimal, "\"30 MPa\"", "\"-30 MPa\""),
               {"[shell] youngs_modulus = \"-30 MPa\": must be > 0"});
  expect_error(replaced(kMinimal, "\"30 MPa\"", "0"), {"[shell] youngs_modulus = 0: must be > 0"});
}

TEST(CaseFileErrors, UnknownLawSuggestsTheClosest) {
  expect_error(
      replaced(kMinimal, "radius = \"2 um\"\n", "radius = \"2 um\"\nlaw = \"neohookean\"\n"),
      {"[shell] law = \"neohookean\"", "\"mooney-rivlin\"", "did you mean \"neo-hookean\""});
  expect_error(replaced(kMinimal, "radius = \"2 um\"\n", "radius = \"2 um\"\nlaw = \"ogden\"\n"),
               {"[shell] law = \"ogden\": must be \"neo-hookean\", \"mooney-rivlin\", \"skalak\" "
                "or \"hookean\""});
}

TEST(CaseFileErrors, UnitThatDoesNotParse) {
  expect_error(replaced(kMinimal, "\"2 um\"", "\"2.1 parsecs\""),
               {"case file cases/x.toml: [shell] radius = \"2.1 parsecs\": unknown unit "
                "\"parsecs\"; a length takes m, cm, mm, um, nm, pm or a bare number in metres"});
  expect_error(replaced(kMinimal, "\"2 um\"", "\"two um\""),
               {"[shell] radius = \"two um\": does not start with a number"});
}

TEST(CaseFileErrors, UnitOfTheWrongDimension) {
  expect_error(replaced(kMinimal, "\"2 um\"", "\"5 Pa\""),
               {"[shell] radius = \"5 Pa\"", "measures a pressure", "a length takes"});
  expect_error(replaced(kMinimal, "\"1e-4 N/m\"", "\"1e-4 N\""),
               {"[cantilever] w0 = \"1e-4 N\"", "measures a force", "a tension takes"});
}

TEST(CaseFileErrors, UnknownKeySuggestsTheClosest) {
  expect_error(replaced(kMinimal, "radius", "radus"),
               {"[shell] radus = \"2 um\": unknown key (did you mean \"radius\"?)",
                "[shell] takes radius, law"});
  expect_error(replaced(kMinimal, "delta_a", "deltaA"),
               {"[cantilever] deltaA = \"50 nm\"", "did you mean \"delta_a\""});
  expect_error(kMinimal + "max_forse = \"1 nN\"\n",
               {"[run] max_forse = \"1 nN\"", "did you mean \"max_force\""});
  expect_error(kMinimal + "colour = \"blue\"\n", {"[run] colour = \"blue\": unknown key;"});
}

TEST(CaseFileErrors, UnknownSection) {
  expect_error(replaced(kMinimal, "[run]", "[runs]"),
               {"unknown section [runs] (did you mean [run]?)", "[substrate]"});
  expect_error("radius = \"2 um\"\n" + kMinimal, {"unknown section [radius]"});
  expect_error(kMinimal + "[fluid]\nkind = \"gas\"\n[fluid.extra]\nx = 1\n",
               {"[fluid] extra = a table: unknown key"});
}

TEST(CaseFileErrors, MissingSection) {
  const std::string no_run = kMinimal.substr(0, kMinimal.find("[run]"));
  expect_error(no_run, {"section [run] is missing"});
  expect_error(replaced(kMinimal, "[cantilever]\nw0 = \"1e-4 N/m\"\ndelta_a = \"50 nm\"\n", ""),
               {"section [cantilever] is missing"});
}

TEST(CaseFileErrors, WrongType) {
  expect_error(kMinimal + "points = \"100\"\n",
               {"[run] points = \"100\": must be an integer, not a string"});
  expect_error(kMinimal + "points = 100.0\n", {"[run] points = 100: must be an integer"});
  expect_error(replaced(kMinimal, "\"2 um\"", "true"),
               {"[shell] radius = true: must be a number or a quoted quantity, not a boolean"});
  expect_error(replaced(kMinimal, "[shell]\n", "[shell]\nlaw = 3\n"),
               {"[shell] law = 3: must be a string, not an integer"});
  expect_error(kMinimal + "snapshots = \"77 nm\"\n",
               {"[run] snapshots = \"77 nm\": must be an array"});
  expect_error(kMinimal + "snapshots = [\"77 nm\", \"2 Pa\"]\n", {"[run] snapshots[1] = \"2 Pa\""});
  expect_error("fluid = 5\n" + kMinimal, {"fluid = 5: must be a section [fluid], not an integer"});
}

TEST(CaseFileErrors, BothModulusPairs) {
  expect_error(replaced(kMinimal, "thickness = \"20 nm\"\n",
                        "thickness = \"20 nm\"\narea_dilatation_modulus = \"0.19 N/m\"\n"),
               {"[shell] youngs_modulus = \"30 MPa\", thickness = \"20 nm\", "
                "area_dilatation_modulus = \"0.19 N/m\"",
                "give exactly one pair"});
}

TEST(CaseFileErrors, NeitherOrHalfAModulusPair) {
  expect_error(replaced(kMinimal, "youngs_modulus = \"30 MPa\"\nthickness = \"20 nm\"\n", ""),
               {"[shell] has no elastic moduli", "youngs_modulus + thickness",
                "area_dilatation_modulus + bending_modulus"});
  expect_error(replaced(kMinimal, "thickness = \"20 nm\"\n", ""),
               {"[shell] thickness is missing; youngs_modulus = \"30 MPa\" needs it"});
  expect_error(replaced(kMinimal, "youngs_modulus = \"30 MPa\"\nthickness = \"20 nm\"\n",
                        "bending_modulus = \"5.8e-16 N m\"\n"),
               {"[shell] area_dilatation_modulus is missing; bending_modulus = \"5.8e-16 N m\""});
}

TEST(CaseFileErrors, ThicknessMustBeSmallerThanRadius) {
  expect_error(replaced(kMinimal, "\"20 nm\"", "\"3 um\""),
               {"[shell] thickness = \"3 um\", radius = \"2 um\": the thickness must be smaller"});
}

TEST(CaseFileErrors, OutOfRange) {
  const std::string shell_line = "radius = \"2 um\"\n";
  expect_error(replaced(kMinimal, "\"2 um\"", "\"-2 um\""),
               {"[shell] radius = \"-2 um\": must be > 0"});
  expect_error(replaced(kMinimal, shell_line, shell_line + "poisson_ratio = 0.6\n"),
               {"[shell] poisson_ratio = 0.6: must be in (-1, 0.5]"});
  expect_error(replaced(kMinimal, shell_line, shell_line + "poisson_ratio = -1\n"),
               {"[shell] poisson_ratio = -1: must be in (-1, 0.5]"});
  expect_error(replaced(kMinimal, shell_line, shell_line + "surface_tension = \"-1 mN/m\"\n"),
               {"[shell] surface_tension = \"-1 mN/m\": must be >= 0"});
  expect_error(replaced(kMinimal, shell_line,
                        shell_line + "law = \"mooney-rivlin\"\nmooney_rivlin_b = -0.1\n"),
               {"[shell] mooney_rivlin_b = -0.1: must be >= 0"});
  expect_error(replaced(kMinimal, "\"50 nm\"", "\"0 nm\""),
               {"[cantilever] delta_a = \"0 nm\": must be > 0"});
  expect_error(kMinimal + "[fluid]\npolytropic_exponent = -1\n",
               {"[fluid] polytropic_exponent = -1: must be >= 0"});
  expect_error(kMinimal + "[fluid]\nambient_pressure = \"-1 bar\"\n",
               {"[fluid] ambient_pressure = \"-1 bar\": must be >= 0"});
}

TEST(CaseFileErrors, RunLimits) {
  expect_error(replaced(kMinimal, "\"400 nm\"", "\"0 nm\""),
               {"[run] max_deformation = \"0 nm\": must be > 0"});
  expect_error(kMinimal + "points = 1\n", {"[run] points = 1: must be in 2..100000"});
  expect_error(kMinimal + "points = 100001\n", {"[run] points = 100001"});
  expect_error(kMinimal + "tolerance = 0.1\n", {"[run] tolerance = 0.1: must be in (0, 1e-2]"});
  expect_error(kMinimal + "tolerance = 0\n", {"[run] tolerance = 0"});
  expect_error(kMinimal + "segments = 1\n",
               {"[run] segments = 1: must be 0 (automatic) or in 2..2000"});
  expect_error(kMinimal + "segments = 2001\n", {"[run] segments = 2001"});
  expect_error(kMinimal + "solver = \"femm\"\n",
               {"[run] solver = \"femm\"", "did you mean \"fem\""});
  expect_error(kMinimal + "integrator = \"rk4\"\n",
               {"[run] integrator = \"rk4\": must be \"cvodes\" or \"odeint\""});
  expect_error(kMinimal + "max_force = \"-1 nN\"\n", {"[run] max_force = \"-1 nN\": must be > 0"});
  expect_error(kMinimal + "snapshots = [\"500 nm\"]\n",
               {"[run] snapshots = [\"500 nm\"]: every snapshot must be in [0, max_deformation]"});
}

TEST(CaseFileErrors, PositiveHamakerExplainsTheSign) {
  const std::string hamaker_wall = "[cantilever]\npotential = \"hamaker\"\nhamaker = \"1e-10 J\"\n";
  const std::string text =
      replaced(kMinimal, "[cantilever]\nw0 = \"1e-4 N/m\"\ndelta_a = \"50 nm\"\n", hamaker_wall);
  expect_error(text, {"[cantilever] hamaker = \"1e-10 J\": must be < 0", "eqn (2)", "repulsive",
                      "write hamaker = \"-1e-10 J\""});
  const Case c = parse_case(replaced(text, "\"1e-10 J\"", "\"-1e-10 J\""), "x.toml");
  EXPECT_DOUBLE_EQ(c.cantilever.hamaker, -1e-10);
  EXPECT_EQ(c.substrate.potential, afm::model::PotentialKind::Hamaker);
  EXPECT_DOUBLE_EQ(c.substrate.hamaker, -1e-10);
}

TEST(CaseFileErrors, KeysThatDoNotApply) {
  expect_error(replaced(kMinimal, "[cantilever]\n", "[cantilever]\ntip_radius = \"20 um\"\n"),
               {"[cantilever] tip_radius = \"20 um\": does not apply", "shape = \"sphere\""});
  expect_error(replaced(kMinimal, "[cantilever]\n", "[cantilever]\nhamaker = \"-1e-10 J\"\n"),
               {"[cantilever] hamaker = \"-1e-10 J\": does not apply"});
  expect_error(replaced(kMinimal, "[shell]\n", "[shell]\nmooney_rivlin_b = 0.5\n"),
               {"[shell] mooney_rivlin_b = 0.5: does not apply", "law = \"mooney-rivlin\""});
  expect_error(replaced(kMinimal, "[shell]\n", "[shell]\nskalak_c = 2\n"),
               {"[shell] skalak_c = 2: does not apply"});
  expect_error(kMinimal + "[fluid]\nkind = \"liquid\"\npolytropic_exponent = 1.07\n",
               {"[fluid] polytropic_exponent = 1.07: does not apply", "eqn 8b"});
}

TEST(CaseFileErrors, WallShapes) {
  expect_error(replaced(kMinimal, "[cantilever]\n", "[cantilever]\nshape = \"sphere\"\n"),
               {"[cantilever] tip_radius is missing"});
  expect_error(replaced(kMinimal, "[cantilever]\n", "[cantilever]\nshape = \"cone\"\n"),
               {"[cantilever] shape = \"cone\": must be \"flat\", \"sphere\", \"paraboloid\" or \"ellipsoid\""});
  expect_error(kMinimal +
                   "[substrate]\nshape = \"sphere\"\ntip_radius = \"1 um\"\nw0 = \"1e-4 N/m\"\n"
                   "delta_a = \"50 nm\"\n",
               {"[substrate] shape = \"sphere\": must be \"flat\""});
  expect_error(kMinimal + "[substrate]\nshape = \"flat\"\n", {"[substrate] w0 is missing"});
}

TEST(CaseFileErrors, EmptyName) {
  expect_error("[case]\nname = \"\"\n" + kMinimal, {"[case] name = \"\": must be a folder name"});
}

TEST(CaseFileErrors, NotToml) {
  expect_error(kMinimal + "points = [\n", {"line", "not valid TOML"});
}

TEST(CaseFileErrors, FileThatCannotBeRead) {
  try {
    read_case("/nonexistent/dir/nothing.toml");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("case file /nonexistent/dir/nothing.toml"),
              std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------
// The shipped case files

std::vector<std::filesystem::path> shipped_cases() {
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::directory_iterator(AFM_SOURCE_DIR "/cases"))
    if (entry.path().extension() == ".toml") out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

Case shipped(const std::string& stem) {
  return read_case(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
}

TEST(CaseFileCases, EveryCaseParses) {
  const auto paths = shipped_cases();
  EXPECT_GE(paths.size(), 14u);
  for (const auto& path : paths) {
    SCOPED_TRACE(path.string());
    Case c;
    ASSERT_NO_THROW(c = read_case(path.string()));
    EXPECT_EQ(c.name, path.stem().string());
    EXPECT_EQ(c.run.points, 100);
    EXPECT_GT(c.run.max_deformation, 0.0);
  }
}

/// The dimensionless groups of eqn (9), with eqn (10) for a polymer shell: an oracle
/// written independently of model::make_model().
TEST(CaseFileCases, PaperValuesInSI) {
  const Case definity = shipped("definity_fig7");
  EXPECT_DOUBLE_EQ(definity.shell.radius, 2.1e-6);
  EXPECT_DOUBLE_EQ(definity.shell.area_dilatation_modulus.value(), 0.19);
  EXPECT_DOUBLE_EQ(definity.shell.bending_modulus.value(), 5.8e-16);
  EXPECT_EQ(definity.shell.law, afm::model::LawKind::MooneyRivlin);
  EXPECT_DOUBLE_EQ(definity.shell.mooney_rivlin_b, 0.5);
  EXPECT_DOUBLE_EQ(definity.run.max_deformation, 4e-7);
  expect_lengths(definity.run.snapshots, {77e-9, 200e-9, 400e-9});

  const Case pahpss = shipped("pahpss_fig4");
  EXPECT_DOUBLE_EQ(pahpss.shell.youngs_modulus.value(), 2.52e8);
  EXPECT_DOUBLE_EQ(pahpss.shell.thickness.value(), 25e-9);
  EXPECT_DOUBLE_EQ(pahpss.cantilever.delta_a, 20e-9);

  const Case ball = shipped("tabletennis_fig6");
  EXPECT_EQ(ball.cantilever.potential, afm::model::PotentialKind::Hamaker);
  EXPECT_DOUBLE_EQ(ball.cantilever.hamaker, -1e-10);
  EXPECT_DOUBLE_EQ(ball.fluid.polytropic_exponent, 0.0);
  EXPECT_DOUBLE_EQ(ball.fluid.ambient_pressure, 0.0);

  const Case pla = shipped("pla_fig10_R5");
  EXPECT_EQ(pla.fluid.kind, afm::model::FluidKind::Liquid);
  EXPECT_EQ(pla.cantilever.shape, afm::model::WallShape::Sphere);
  EXPECT_DOUBLE_EQ(pla.cantilever.tip_radius, 20e-6);
  EXPECT_EQ(pla.substrate.shape, afm::model::WallShape::Flat);
}

} // namespace
