// `afmshell import`: the output contract (force_distance.csv, import.json, deformation.csv)
// and exit code 2 with nothing written for bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "problems/cli.hpp"
#include "test_import_synthetic.hpp"

namespace {

namespace fs = std::filesystem;
using afm::testcases::run_afmshell;
using afm::testcases::slurp;

const afm::testdata::Truth kTruth;
const afm::testdata::Curve kCurve = afm::testdata::make_curve(kTruth);

std::string scratch() { return afm::testcases::scratch_dir("import_cli"); }
std::string repo(const std::string& rel) { return std::string(AFM_SOURCE_DIR) + "/" + rel; }

TEST(ImportCli, JpkForceWithCaseWritesTheContract) {
  const std::string d = scratch();
  const std::string in = d + "/curve.jpk-force", out = d + "/out_jpk";
  afm::testdata::write_zip(in, afm::testdata::jpk_entries(kTruth, kCurve));
  std::string log;
  ASSERT_EQ(run_afmshell("import " + in + " --out " + out + " --case " + repo("cases/tabletennis_fig6.toml"), d, log), 0) << log;
  const std::string csv = slurp(out + "/force_distance.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "segment,time_s,height_piezo_m,height_measured_m,deflection_m,force_N,tip_position_m");
  const auto j = nlohmann::json::parse(slurp(out + "/import.json"));
  for (const char* key : {"format", "source", "spring_constant_N_per_m", "sensitivity_m_per_V", "points", "segments", "header"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["format"], "jpk-force");
  EXPECT_EQ(j["points"], kTruth.approach + kTruth.retract);
  EXPECT_EQ(j["segments"][1]["name"], "retract");
  EXPECT_EQ(j["segments"][1]["points"], kTruth.retract);
  EXPECT_NEAR(j["spring_constant_N_per_m"].get<double>(), kTruth.k, 1e-15);
  EXPECT_TRUE(j["header"].contains("jpk-data-file"));
  const auto& c = j["contact"];
  EXPECT_EQ(c["method"], "piecewise-fit") << "Hamaker case: the fit";
  EXPECT_EQ(c["arrangement"], "symmetric");
  EXPECT_EQ(c["deformation"]["per_pole_factor"], 0.5);
  EXPECT_NEAR(c["contact_height_m"].get<double>(), kTruth.contact_height, 2 * c["contact_uncertainty_m"].get<double>());
  std::istringstream def(slurp(out + "/deformation.csv"));
  std::string line;
  std::getline(def, line);
  EXPECT_EQ(line, "delta_c_m,force_N");
  std::size_t n = 0;
  double last_delta = 0, last_force = 0;
  while (std::getline(def, line)) {
    ++n;
    last_delta = std::stod(line.substr(0, line.find(',')));
    last_force = std::stod(line.substr(line.find(',') + 1));
  }
  EXPECT_EQ(n, kTruth.approach);
  EXPECT_NEAR(last_delta, kCurve.delta_true[kTruth.approach - 1], 3e-9);
  EXPECT_NEAR(last_force, kCurve.force_true[kTruth.approach - 1], 1e-10);
}

TEST(ImportCli, AdhesiveCaseUsesZeroForceContact) {
  const std::string d = scratch();
  const std::string in = d + "/curve.tab", out = d + "/out_tab";
  afm::testdata::write(in, afm::testdata::tab_text(kTruth, kCurve));
  std::string log;
  ASSERT_EQ(run_afmshell("import " + in + " --out " + out + " --case " + repo("cases/definity_fig7.toml"), d, log), 0) << log;
  const auto j = nlohmann::json::parse(slurp(out + "/import.json"));
  EXPECT_EQ(j["contact"]["method"], "zero-force");
  EXPECT_NEAR(j["contact"]["contact_height_m"].get<double>(), kTruth.contact_height, 5e-9);
}

TEST(ImportCli, GivenContactPoint) {
  const std::string d = scratch();
  const std::string in = d + "/given.tab", out = d + "/out_given";
  afm::testdata::write(in, afm::testdata::tab_text(kTruth, kCurve));
  std::string log;
  ASSERT_EQ(run_afmshell("import " + in + " --out " + out + " --case " + repo("cases/tabletennis_fig6.toml") +
                             " --contact-point '1.61 um'", d, log), 0) << log;
  const auto j = nlohmann::json::parse(slurp(out + "/import.json"));
  EXPECT_EQ(j["contact"]["method"], "given");
  EXPECT_NEAR(j["contact"]["contact_height_m"].get<double>(), 1.61e-6, 1e-15);
}

TEST(ImportCli, MeasuredHeightOnRequest) {
  const std::string d = scratch();
  const std::string in = d + "/measured.tab", out = d + "/out_measured";
  afm::testdata::write(in, afm::testdata::tab_text(kTruth, kCurve));
  std::string log;
  ASSERT_EQ(run_afmshell("import " + in + " --out " + out + " --case " + repo("cases/tabletennis_fig6.toml") +
                             " --height measured", d, log), 0) << log;
  const auto j = nlohmann::json::parse(slurp(out + "/import.json"));
  EXPECT_EQ(j["contact"]["height_column"], "height_measured_m");
  EXPECT_NEAR(j["contact"]["contact_height_m"].get<double>(), kTruth.contact_height + 5e-6, 5e-9) << "measured = piezo + 5 um";
}

TEST(ImportCli, Latin1HeaderValuesAndReservedKeys) {
  // JPK properties files are Latin-1 ("\xb5m"); a header key may also be one import.json uses.
  auto e = afm::testdata::jpk_entries(kTruth, kCurve);
  e[0].data += "segments=3\nforce-scan-series.description.probe=tipless 2 \xb5m\n";
  const std::string d = scratch();
  const std::string in = d + "/latin1.jpk-force", out = d + "/out_latin1";
  afm::testdata::write_zip(in, e);
  std::string log;
  ASSERT_EQ(run_afmshell("import " + in + " --out " + out, d, log), 0) << log;
  const auto j = nlohmann::json::parse(slurp(out + "/import.json"));
  EXPECT_TRUE(j["header"]["segments"].is_object());
  EXPECT_EQ(j["header"]["force-scan-series.description.probe"], "tipless 2 \xef\xbf\xbdm");
}

TEST(ImportCli, BadInputExitsTwoAndWritesNothing) {
  const std::string d = scratch();
  const std::string in = d + "/volts.csv";
  afm::testdata::write(in, afm::testdata::workshop_text(kTruth, kCurve, true));
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"import " + in + " --out " + d + "/bad1", "--sensitivity"},
      {"import " + in + " --out " + d + "/bad2 --sensitivity '40 nm/V'", "--spring-constant"},
      {"import " + in + " --out " + d + "/bad3 --sensitivity 4e-8 --spring-constant -1", "allowed: > 0"},
      {"import " + in + " --out " + d + "/bad4 --sensitivity 4e-8 --spring-constant 0.05 --case " +
           repo("cases/tabletennis_fig6.toml") + " --contact-point '9 um'", "outside the approach"},
      {"import " + in + " --out " + d + "/bad5 --sensitivity 4e-8 --spring-constant 0.05 --contact-point 1e-6", "need --case"},
      {"import " + d + "/absent.tab --out " + d + "/bad6", "no such file"},
  };
  int i = 0;
  for (const auto& c : cases) {
    std::string log;
    EXPECT_EQ(run_afmshell(c.args, d, log), 2) << c.args << "\n" << log;
    EXPECT_NE(log.find(c.expect), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(d + "/bad" + std::to_string(++i))) << "nothing written: " << c.args;
  }
}

} // namespace
