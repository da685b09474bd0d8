// The committed example files of tests/data/import/ (one synthetic curve in each instrument's
// layout, tests/data/import/README.md) read back with the calibration, tilt and contact point
// they were written with. AFM_REGENERATE_IMPORT_DATA=1 rewrites them first.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "analysis/contact_point.hpp"
#include "io/force_curve.hpp"
#include "test_import_synthetic.hpp"

namespace {

namespace fs = std::filesystem;
using afm::testdata::Truth;

Truth example_truth() {
  Truth t;
  t.approach = 200;
  t.retract = 100;
  t.seed = 11;
  return t;
}

const fs::path kDir = fs::path(AFM_SOURCE_DIR) / "tests/data/import";
constexpr double kNovaSensitivity = 3e-2; // m per A of DFL

class ImportFiles : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    if (!std::getenv("AFM_REGENERATE_IMPORT_DATA")) return;
    const Truth t = example_truth();
    const auto c = afm::testdata::make_curve(t);
    fs::create_directories(kDir);
    afm::testdata::write(kDir / "curve.tab", afm::testdata::tab_text(t, c));
    afm::testdata::write_zip(kDir / "curve.jpk-force", afm::testdata::jpk_entries(t, c));
    afm::testdata::write(kDir / "force-save.txt", afm::testdata::jpk_txt_text(t, c));
    afm::testdata::write(kDir / "workshop_force.csv", afm::testdata::workshop_text(t, c, false));
    afm::testdata::write(kDir / "workshop_volts.csv", afm::testdata::workshop_text(t, c, true));
    afm::testdata::write(kDir / "nova.txt", afm::testdata::ntmdt_text(t, c, kNovaSensitivity));
    afm::testdata::write(kDir / "plain.csv", afm::testdata::plain_text(c));
  }
};

void check(const std::string& name, const afm::io::ImportOptions& o, const std::string& format) {
  SCOPED_TRACE(name);
  const Truth t = example_truth();
  const auto truth = afm::testdata::make_curve(t);
  const auto c = afm::io::read_force_file(kDir / name, o);
  EXPECT_EQ(c.format, format);
  ASSERT_EQ(c.segments.at(0).points, t.approach);
  EXPECT_NEAR(*c.spring_constant, t.k, 1e-9 * t.k);
  const auto r = afm::analysis::baseline_and_contact(c, {});
  EXPECT_LT(r.contact_uncertainty, 5e-9);
  EXPECT_LE(std::abs(r.contact_height - t.contact_height), 2 * r.contact_uncertainty + 1e-10)
      << r.contact_height << " +- " << r.contact_uncertainty;
  EXPECT_NEAR(r.baseline_slope, t.tilt, 0.03 * std::abs(t.tilt));
  double worst = 0;
  for (std::size_t i = 0; i < t.approach; ++i)
    if (truth.delta_true[i] > 20e-9) worst = std::max(worst, std::abs(r.force[i] - truth.force_true[i]));
  EXPECT_LT(worst, 5 * t.noise) << "largest force error after contact";
  EXPECT_NEAR(r.delta_c.back(), truth.delta_true[t.approach - 1], 3 * r.contact_uncertainty + 5 * t.noise / t.k);
}

TEST_F(ImportFiles, Tab) { check("curve.tab", {}, "tab"); }
TEST_F(ImportFiles, JpkForce) { check("curve.jpk-force", {}, "jpk-force"); }
TEST_F(ImportFiles, JpkText) { check("force-save.txt", {}, "jpk-txt"); }
TEST_F(ImportFiles, WorkshopForce) { check("workshop_force.csv", {}, "workshop"); }

TEST_F(ImportFiles, WorkshopVolts) {
  afm::io::ImportOptions o;
  o.spring_constant = example_truth().k;
  o.sensitivity = example_truth().sensitivity;
  check("workshop_volts.csv", o, "workshop");
}

TEST_F(ImportFiles, Nova) {
  afm::io::ImportOptions o;
  o.spring_constant = example_truth().k;
  o.sensitivity = kNovaSensitivity;
  check("nova.txt", o, "ntmdt");
}

TEST_F(ImportFiles, Plain) {
  afm::io::ImportOptions o;
  o.spring_constant = example_truth().k;
  check("plain.csv", o, "plain");
}

} // namespace
