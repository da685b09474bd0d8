// Each instrument format, written in its own layout from one synthetic curve with known
// spring constant, sensitivity, tilt and contact point, reads back as that curve; the
// baseline and contact-point step recovers the force-deformation curve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "analysis/contact_point.hpp"
#include "io/force_curve.hpp"
#include "io/import_text.hpp"
#include "problems/cli.hpp"
#include "test_import_synthetic.hpp"

namespace {

using afm::testdata::Truth;
namespace fs = std::filesystem;

const Truth kTruth;
const afm::testdata::Curve kCurve = afm::testdata::make_curve(kTruth);

fs::path scratch() { return afm::testcases::scratch_dir("import_formats"); }

/// Force and deformation after the contact point match the synthetic truth; contact height
/// within its stated uncertainty; tilt and offset recovered.
void expect_recovered(const afm::io::ForceCurve& c, double force_scale = 1.0) {
  ASSERT_TRUE(c.spring_constant.has_value());
  const auto r = afm::analysis::baseline_and_contact(c, {});
  SCOPED_TRACE(c.format);
  std::printf("%s: contact %+.3f nm off, sigma %.3f nm; tilt %.5g N/m (true %.5g); noise %.3g N\n", c.format.c_str(),
              (r.contact_height - kTruth.contact_height) * 1e9, r.contact_uncertainty * 1e9, r.baseline_slope,
              force_scale * kTruth.tilt, r.noise);
  EXPECT_EQ(r.method, "piecewise-fit");
  EXPECT_GT(r.contact_uncertainty, 0.0);
  EXPECT_LT(r.contact_uncertainty, 5e-9);
  EXPECT_LE(std::abs(r.contact_height - kTruth.contact_height), 2 * r.contact_uncertainty)
      << "contact " << r.contact_height << " +- " << r.contact_uncertainty;
  EXPECT_NEAR(r.baseline_slope, force_scale * kTruth.tilt, 0.02 * std::abs(kTruth.tilt));
  EXPECT_NEAR(r.noise, force_scale * kTruth.noise, 0.25 * kTruth.noise);
  double sf = 0, sd = 0;
  std::size_t n = 0;
  for (std::size_t j = 0; j < r.rows.size(); ++j) {
    const std::size_t i = j;  // the approach comes first in every synthetic file
    if (kCurve.delta_true[i] <= 20e-9) continue;
    sf += std::pow(r.force[j] - force_scale * kCurve.force_true[i], 2);
    sd += r.delta_c[j] - kCurve.delta_true[i];
    ++n;
  }
  ASSERT_GT(n, 200u);
  EXPECT_LT(std::sqrt(sf / n), 1.5 * force_scale * kTruth.noise + 2e-12) << "force rms error";
  EXPECT_LT(std::abs(sd / n), 2 * r.contact_uncertainty + 1e-9) << "mean Delta_C error";
}

TEST(ImportFormats, TabCrlfWithMetadata) {
  const fs::path p = scratch() / "curve.tab";
  afm::testdata::write(p, afm::testdata::tab_text(kTruth, kCurve));
  const auto c = afm::io::read_force_file(p, {});
  EXPECT_EQ(c.format, "tab");
  ASSERT_EQ(c.points(), kTruth.approach + kTruth.retract);
  ASSERT_EQ(c.segments.size(), 2u);
  EXPECT_EQ(c.segments[0].points, kTruth.approach);
  EXPECT_DOUBLE_EQ(*c.spring_constant, kTruth.k);
  EXPECT_DOUBLE_EQ(*c.sensitivity, kTruth.sensitivity);
  EXPECT_NEAR(c.height_measured[10] - c.height_piezo[10], 5e-6, 1e-12);
  EXPECT_NEAR(c.deflection[300], c.force[300] / kTruth.k, 1e-20);
  EXPECT_EQ(c.header["instrument"], "synthetic");
  expect_recovered(c);
}

TEST(ImportFormats, TabSpringConstantOptionRescalesForce) {
  const fs::path p = scratch() / "rescale.tab";
  afm::testdata::write(p, afm::testdata::tab_text(kTruth, kCurve));
  afm::io::ImportOptions o;
  o.spring_constant = 1.2 * kTruth.k;
  const auto c = afm::io::read_force_file(p, o);
  const auto ref = afm::io::read_force_file(p, {});
  EXPECT_NEAR(c.force[500] / ref.force[500], 1.2, 1e-12);
  EXPECT_NEAR(c.deflection[500], ref.deflection[500], 1e-20);
}

TEST(ImportFormats, JpkForceZipWithSharedDataAndEncoders) {
  const fs::path p = scratch() / "curve.jpk-force";
  afm::testdata::write_zip(p, afm::testdata::jpk_entries(kTruth, kCurve));
  const auto c = afm::io::read_force_file(p, {});
  EXPECT_EQ(c.format, "jpk-force");
  ASSERT_EQ(c.points(), kTruth.approach + kTruth.retract);
  EXPECT_EQ(c.segments[0].name, "extend");
  EXPECT_EQ(c.segments[1].name, "retract");
  EXPECT_NEAR(*c.spring_constant, kTruth.k, 1e-15);
  EXPECT_NEAR(*c.sensitivity, kTruth.sensitivity, 1e-20);
  double worst = 0;
  for (std::size_t i = 0; i < c.points(); ++i) {
    worst = std::max(worst, std::abs(c.force[i] - kCurve.force[i]));
    ASSERT_NEAR(c.height_piezo[i], kCurve.height[i], 1e-13);
  }
  EXPECT_LT(worst, 0.5 * 10.0 / 32768 * kTruth.k * kTruth.sensitivity * 1.01) << "16-bit quantisation";
  EXPECT_NEAR(c.time[kTruth.approach], kTruth.dt * kTruth.approach, 1e-12);
  expect_recovered(c);
}

TEST(ImportFormats, JpkForceOlderLayoutWithDirectChannelKeys) {
  // Older files carry every channel key in the segment header, no shared-data.
  auto e = afm::testdata::jpk_entries(kTruth, kCurve);
  std::string direct;
  for (const auto& x : e)
    if (x.name == "shared-data/header.properties")
      for (const auto line : afm::io::detail::split(x.data, '\n')) {
        std::string l(line);
        if (l.rfind("lcd-info.0.encoder.", 0) == 0) direct += "channel.vDeflection.data." + l.substr(11) + "\n";
        else if (l.rfind("lcd-info.0.conversion-set.", 0) == 0) direct += "channel.vDeflection." + l.substr(11) + "\n";
      }
  std::vector<afm::testdata::ZipEntry> old;
  for (auto x : e) {
    if (x.name == "shared-data/header.properties") continue;
    if (x.name.ends_with("segment-header.properties")) {
      const std::string lcd = "channel.vDeflection.lcd-info.*=0\n";
      x.data.erase(x.data.find(lcd), lcd.size());
      x.data += direct;
    }
    old.push_back(x);
  }
  const fs::path p = scratch() / "old.jpk-force";
  afm::testdata::write_zip(p, old);
  const auto c = afm::io::read_force_file(p, {});
  EXPECT_NEAR(*c.sensitivity, kTruth.sensitivity, 1e-20);
  EXPECT_NEAR(c.force[400], kCurve.force[400], 0.5 * 10.0 / 32768 * kTruth.k * kTruth.sensitivity * 1.01);
  expect_recovered(c);
}

TEST(ImportFormats, JpkForceUncalibratedNeedsOptions) {
  const fs::path p = scratch() / "uncal.jpk-force";
  afm::testdata::write_zip(p, afm::testdata::jpk_entries(kTruth, kCurve, false));
  try {
    afm::io::read_force_file(p, {});
    FAIL() << "no error";
  } catch (const afm::io::ImportError& e) {
    EXPECT_NE(std::string(e.what()).find("--sensitivity"), std::string::npos) << e.what();
  }
  afm::io::ImportOptions o;
  o.sensitivity = kTruth.sensitivity;
  o.spring_constant = kTruth.k;
  expect_recovered(afm::io::read_force_file(p, o));
}

TEST(ImportFormats, JpkTextExport) {
  const fs::path p = scratch() / "force-save.txt";
  afm::testdata::write(p, afm::testdata::jpk_txt_text(kTruth, kCurve));
  const auto c = afm::io::read_force_file(p, {});
  EXPECT_EQ(c.format, "jpk-txt");
  EXPECT_EQ(c.segments[0].name, "extend");
  EXPECT_DOUBLE_EQ(*c.spring_constant, kTruth.k);
  EXPECT_FALSE(c.height_measured.empty());
  EXPECT_EQ(c.header["force-settings.type"], "relative-force-settings");
  expect_recovered(c);
}

TEST(ImportFormats, JpkTextExportWithPauseAndInstrumentColumns) {
  // The columns and units of a CellHesion export, and an extended pause between the segments.
  std::ostringstream o;
  o << "# TEXT EXPORT\n# force-settings.extended-pause-time: 0.05\n#\n";
  const char* names[] = {"extend", "pause", "retract"};
  for (int s = 0; s < 3; ++s) {
    o << "# segmentIndex: " << s << "\n# recorded-num-points: 3000\n# segment: " << names[s] << "\n"
      << "# columns: smoothedMeasuredHeight vDeflection height cellhesion-height smoothedCapacitiveSensorHeight "
         "capacitiveSensorHeight measuredHeight seriesTime time\n"
      << "# heightMultiplier: 0.7\n# sensitivity: " << afm::testdata::g(kTruth.sensitivity) << "\n# springConstant: "
      << afm::testdata::g(kTruth.k) << "\n# calibrationSlots: nominal force nominal calibrated nominal nominal nominal elapsed elapsed\n"
      << "# units: m N m m m m m s s\n#\n";
    auto row = [&](std::size_t i, double t) {
      const std::string h = afm::testdata::g(kCurve.height[i] + 5e-6, 9);
      o << h << ' ' << afm::testdata::g(kCurve.force[i], 9) << ' ' << afm::testdata::g(kCurve.height[i], 9) << ' '
        << afm::testdata::g(kCurve.height[i] * 0.7, 9) << ' ' << h << ' ' << h << ' ' << h << ' ' << afm::testdata::g(t) << ' '
        << afm::testdata::g(t) << "\n";
    };
    if (s == 1)
      for (int i = 0; i < 50; ++i) row(kTruth.approach - 1, kCurve.time[kTruth.approach - 1] + 1e-3 * i);
    else
      for (std::size_t i = 0; i < kCurve.time.size(); ++i)
        if (kCurve.segment[i] == (s ? 1 : 0)) row(i, kCurve.time[i]);
    o << "\n";
  }
  const fs::path p = scratch() / "pause.txt";
  afm::testdata::write(p, o.str());
  const auto c = afm::io::read_force_file(p, {});
  ASSERT_EQ(c.segments.size(), 3u);
  EXPECT_EQ(c.segments[0].name, "extend");
  EXPECT_EQ(c.segments[1].name, "retract");
  EXPECT_EQ(c.segments[1].points, kTruth.retract);
  EXPECT_EQ(c.segments[2].name, "pause");
  EXPECT_EQ(c.segments[2].points, 50u);
  EXPECT_EQ(c.segment[kTruth.approach], 2) << "rows stay in file order, the pause numbered 2";
  EXPECT_NEAR(c.height_measured[0] - c.height_piezo[0], 5e-6, 1e-12);
  expect_recovered(c);
}

TEST(ImportFormats, WorkshopForceColumns) {
  const fs::path p = scratch() / "ws_force.csv";
  afm::testdata::write(p, afm::testdata::workshop_text(kTruth, kCurve, false));
  const auto c = afm::io::read_force_file(p, {});
  EXPECT_EQ(c.format, "workshop");
  EXPECT_NEAR(*c.sensitivity, kTruth.sensitivity, 1e-16);
  EXPECT_NEAR(*c.spring_constant, kTruth.k, 1e-12);
  EXPECT_NEAR(c.height_measured[0], kTruth.h_start, 1e-12);
  EXPECT_EQ(c.segments[0].points, kTruth.approach);
  expect_recovered(c);
}

TEST(ImportFormats, WorkshopVoltsNeedSpringConstantAndSensitivity) {
  const fs::path p = scratch() / "ws_volts.csv";
  afm::testdata::write(p, afm::testdata::workshop_text(kTruth, kCurve, true));
  try {
    afm::io::read_force_file(p, {});
    FAIL() << "no error";
  } catch (const afm::io::ImportError& e) {
    EXPECT_NE(std::string(e.what()).find("--sensitivity"), std::string::npos) << e.what();
  }
  afm::io::ImportOptions o;
  o.sensitivity = kTruth.sensitivity;
  try {
    afm::io::read_force_file(p, o);
    FAIL() << "no error";
  } catch (const afm::io::ImportError& e) {
    EXPECT_NE(std::string(e.what()).find("--spring-constant"), std::string::npos) << e.what();
  }
  o.spring_constant = kTruth.k;
  const auto c = afm::io::read_force_file(p, o);
  EXPECT_NEAR(c.force[300], kCurve.force[300], 1e-6 * std::abs(kCurve.force[300]) + 1e-15);
  expect_recovered(c);
}

TEST(ImportFormats, NtmdtDecimalCommas) {
  const fs::path p = scratch() / "nova.txt";
  const double sens = 3e-2;  // m per A of DFL signal
  afm::testdata::write(p, afm::testdata::ntmdt_text(kTruth, kCurve, sens));
  afm::io::ImportOptions o;
  o.sensitivity = sens;
  o.spring_constant = kTruth.k;
  const auto c = afm::io::read_force_file(p, o);
  EXPECT_EQ(c.format, "ntmdt");
  ASSERT_EQ(c.segments[0].points, kTruth.approach);
  EXPECT_NEAR(c.height_measured[0], kTruth.h_start, 1e-12);
  EXPECT_NEAR(c.force[250], kCurve.force[250], 1e-7 * std::abs(kCurve.force[250]) + 1e-16);
  expect_recovered(c);
}

TEST(ImportFormats, NtmdtConstantPaddingIsCut) {
  // Nova pads the contact end of a DFL column with a repeated value (saturation, export).
  const double sens = 3e-2;
  std::string text = afm::testdata::ntmdt_text(kTruth, kCurve, sens);
  const std::string line0 = text.substr(0, text.find('\n'));
  const auto first = afm::io::detail::split(line0, '\t');
  std::string pad;
  for (int i = 0; i < 20; ++i) pad += "-999" + std::to_string(i) + "\t" + std::string(first[1]) + "\t" + std::string(first[2]) + "\n";
  const fs::path p = scratch() / "padded.txt";
  afm::testdata::write(p, pad + text);
  afm::io::ImportOptions o;
  o.sensitivity = sens;
  o.spring_constant = kTruth.k;
  const auto c = afm::io::read_force_file(p, o);
  EXPECT_EQ(c.segments[0].points, kTruth.approach) << "the run of equal values cut to its last row, the first real one";
  EXPECT_NEAR(c.height_measured[kTruth.approach - 1], kTruth.h_end, 1e-12);
}

TEST(ImportFormats, PlainCsvUnitsInHeader) {
  const fs::path p = scratch() / "plain.csv";
  afm::testdata::write(p, afm::testdata::plain_text(kCurve));
  afm::io::ImportOptions o;
  o.spring_constant = kTruth.k;
  const auto c = afm::io::read_force_file(p, o);
  EXPECT_EQ(c.format, "plain");
  EXPECT_NEAR(c.height_piezo[3], kCurve.height[3], 1e-15);
  EXPECT_NEAR(c.force[3], kCurve.force[3], 1e-19);
  expect_recovered(c);
}

TEST(ImportFormats, PlainTsvDeflectionInNanometres) {
  const fs::path p = scratch() / "plain.tsv";
  std::string text = "z_nm\tdeflection_nm\n";
  for (std::size_t i = 0; i < kCurve.time.size(); ++i)
    text += afm::testdata::g(kCurve.height[i] * 1e9) + "\t" + afm::testdata::g(kCurve.force[i] / kTruth.k * 1e9) + "\n";
  afm::testdata::write(p, text);
  afm::io::ImportOptions o;
  o.spring_constant = kTruth.k;
  const auto c = afm::io::read_force_file(p, o);
  ASSERT_EQ(c.segments.size(), 2u) << "split at the height's turning point";
  EXPECT_EQ(c.segments[0].points, kTruth.approach);
  EXPECT_NEAR(c.force[100], kCurve.force[100], 1e-18);
  expect_recovered(c);
}

TEST(ImportFormats, ForceDistanceCsvReadsBack) {
  const fs::path dir = scratch() / "roundtrip";
  const fs::path p = scratch() / "rt.tab";
  afm::testdata::write(p, afm::testdata::tab_text(kTruth, kCurve));
  std::string out;
  ASSERT_EQ(afm::testcases::run_afmshell("import " + p.string() + " --out " + dir.string() + " -q", scratch(), out), 0) << out;
  afm::io::ImportOptions o;
  o.spring_constant = kTruth.k;
  const auto back = afm::io::read_force_file(dir / "force_distance.csv", o);
  const auto orig = afm::io::read_force_file(p, {});
  ASSERT_EQ(back.points(), orig.points());
  EXPECT_TRUE(back.time.size() == orig.time.size());
  for (std::size_t i = 0; i < orig.points(); i += 37) {
    EXPECT_EQ(back.segment[i], orig.segment[i]);
    EXPECT_NEAR(back.force[i], orig.force[i], 1e-9 * std::abs(orig.force[i]));
    EXPECT_NEAR(back.height_measured[i], orig.height_measured[i], 1e-15);
  }
}

TEST(ContactPoint, ZeroForceAfterAdhesiveDip) {
  const Truth& t = kTruth;
  const double jump = 0.4e-9, width = 15e-9;
  auto dip = [&](double travel) { return -jump * std::exp(-std::pow(travel / width, 2)); };
  std::vector<double> h, f;
  for (std::size_t i = 0; i < t.approach; ++i) {
    h.push_back(kCurve.height[i]);
    f.push_back(kCurve.force[i] + dip(t.contact_height - kCurve.height[i]));
  }
  // Upward zero crossing of the noise-free signal less the baseline line extended to it (the
  // method's definition; the synthetic tilt itself stops at first touch, tilt * u after it).
  double zero = 0;
  for (double u = 0; u < 100e-9; u += 0.01e-9)
    if (afm::testdata::shell_force(t, u) + dip(u) + t.tilt * u <= 0) zero = u;
  afm::analysis::ContactOptions o;
  o.method = afm::analysis::ContactMethod::ZeroForce;
  const auto r = afm::analysis::baseline_and_contact(h, f, t.k, o);
  std::printf("zero-force: contact %+.3f nm off, sigma %.3f nm; tilt %.5g N/m\n",
              (r.contact_height - (t.contact_height - zero)) * 1e9, r.contact_uncertainty * 1e9, r.baseline_slope);
  EXPECT_EQ(r.method, "zero-force");
  EXPECT_GT(zero, 5e-9);
  EXPECT_GT(r.contact_uncertainty, 0.0);
  EXPECT_LT(r.contact_uncertainty, 3e-9);
  EXPECT_NEAR(r.contact_height, t.contact_height - zero, 2 * r.contact_uncertainty);
  EXPECT_NEAR(r.baseline_slope, t.tilt, 0.05 * std::abs(t.tilt));
}

TEST(ContactPoint, GivenContactPointOverridesSearch) {
  std::vector<double> h(kCurve.height.begin(), kCurve.height.begin() + kTruth.approach);
  std::vector<double> f(kCurve.force.begin(), kCurve.force.begin() + kTruth.approach);
  afm::analysis::ContactOptions o;
  o.contact_height = 1.59e-6;
  const auto r = afm::analysis::baseline_and_contact(h, f, kTruth.k, o);
  EXPECT_EQ(r.method, "given");
  EXPECT_DOUBLE_EQ(r.contact_height, 1.59e-6);
  EXPECT_EQ(r.contact_uncertainty, 0.0);
  EXPECT_NEAR(r.baseline_slope, kTruth.tilt, 0.03 * std::abs(kTruth.tilt));
  o.contact_height = 3e-6;
  EXPECT_THROW(afm::analysis::baseline_and_contact(h, f, kTruth.k, o), std::invalid_argument);
}

} // namespace

namespace {

TEST(ContactPoint, StatedUncertaintyOverSeeds) {
  int within1 = 0, within2 = 0;
  double mean = 0, mean_sigma = 0;
  const int runs = 60;
  for (int s = 0; s < runs; ++s) {
    Truth t;
    t.seed = 1000 + s;
    const auto c = afm::testdata::make_curve(t);
    std::vector<double> h(c.height.begin(), c.height.begin() + t.approach), f(c.force.begin(), c.force.begin() + t.approach);
    const auto r = afm::analysis::baseline_and_contact(h, f, t.k, {});
    const double err = r.contact_height - t.contact_height;
    within1 += std::abs(err) <= r.contact_uncertainty;
    within2 += std::abs(err) <= 2 * r.contact_uncertainty;
    mean += err / runs;
    mean_sigma += r.contact_uncertainty / runs;
  }
  std::printf("seeds: %d/%d within 1 sigma, %d/%d within 2 sigma; mean error %+.3f nm, mean sigma %.3f nm\n", within1, runs,
              within2, runs, mean * 1e9, mean_sigma * 1e9);
  EXPECT_GE(within1, 0.55 * runs) << "1 sigma covers about 68 %";
  EXPECT_GE(within2, 0.90 * runs) << "2 sigma covers about 95 %";
  EXPECT_LT(std::abs(mean), 0.3 * mean_sigma) << "no bias";
  EXPECT_LT(mean_sigma, 1e-9);
}

} // namespace

namespace {

TEST(ContactPoint, ZeroForceUncertaintyOverSeeds) {
  const double jump = 0.4e-9, width = 15e-9;
  auto dip = [&](double travel) { return -jump * std::exp(-std::pow(travel / width, 2)); };
  Truth t;
  double zero = 0;  // as in ZeroForceAfterAdhesiveDip
  for (double u = 0; u < 100e-9; u += 0.01e-9)
    if (afm::testdata::shell_force(t, u) + dip(u) + t.tilt * u <= 0) zero = u;
  int within1 = 0, within2 = 0;
  double mean = 0, mean_sigma = 0;
  const int runs = 60;
  for (int s = 0; s < runs; ++s) {
    t.seed = 2000 + s;
    const auto c = afm::testdata::make_curve(t);
    std::vector<double> h, f;
    for (std::size_t i = 0; i < t.approach; ++i)
      h.push_back(c.height[i]), f.push_back(c.force[i] + dip(t.contact_height - c.height[i]));
    afm::analysis::ContactOptions o;
    o.method = afm::analysis::ContactMethod::ZeroForce;
    const auto r = afm::analysis::baseline_and_contact(h, f, t.k, o);
    const double err = r.contact_height - (t.contact_height - zero);
    within1 += std::abs(err) <= r.contact_uncertainty;
    within2 += std::abs(err) <= 2 * r.contact_uncertainty;
    mean += err / runs;
    mean_sigma += r.contact_uncertainty / runs;
  }
  std::printf("zero-force seeds: %d/%d within 1 sigma, %d/%d within 2 sigma; mean error %+.3f nm, mean sigma %.3f nm\n",
              within1, runs, within2, runs, mean * 1e9, mean_sigma * 1e9);
  EXPECT_GE(within1, 0.55 * runs) << "1 sigma covers about 68 %";
  EXPECT_GE(within2, 0.90 * runs) << "2 sigma covers about 95 %";
  EXPECT_LT(std::abs(mean), 0.3 * mean_sigma) << "no bias";
}

} // namespace
