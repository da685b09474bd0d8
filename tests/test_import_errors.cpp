// Bad inputs to the importer: each kind gets its own message naming the file, the place
// (line, column) where there is one, and what is allowed or which option supplies it.
#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>

#include "analysis/contact_point.hpp"
#include "io/force_curve.hpp"
#include "problems/cli.hpp"
#include "test_import_synthetic.hpp"

namespace {

namespace fs = std::filesystem;
using afm::testdata::write;

const afm::testdata::Truth kTruth;
const afm::testdata::Curve kCurve = afm::testdata::make_curve(kTruth);

fs::path dir() { return afm::testcases::scratch_dir("import_errors"); }

fs::path file(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  write(p, text);
  return p;
}

std::string rows(std::size_t n, const std::string& sep = ",") {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += std::to_string(2.0 - 0.01 * i) + sep + std::to_string(0.001 * i) + "\n";
  return s;
}

void expect_error(const fs::path& p, const afm::io::ImportOptions& o, std::initializer_list<std::string> parts) {
  try {
    afm::io::read_force_file(p, o);
    ADD_FAILURE() << p << ": no error";
  } catch (const afm::io::ImportError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p.string()), std::string::npos) << "names the file: " << m;
    for (const auto& part : parts) EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' in: " << m;
  }
}

afm::io::ImportOptions with_k() {
  afm::io::ImportOptions o;
  o.spring_constant = 0.05;
  return o;
}

TEST(ImportErrors, MissingFile) { expect_error(dir() / "nothing.csv", {}, {"no such file"}); }

TEST(ImportErrors, UnknownFormat) {
  expect_error(file("x.bin", std::string("\x01\x02zzz", 5)), {}, {"cannot tell the format", "--format", "jpk-force"});
}

TEST(ImportErrors, UnknownFormatName) {
  afm::io::ImportOptions o;
  o.format = "bruker";
  expect_error(file("f.csv", "height_nm,force_nN\n" + rows(20)), o, {"--format bruker", "allowed: tab, jpk-force"});
}

TEST(ImportErrors, TruncatedZip) {
  const fs::path p = dir() / "cut.jpk-force";
  afm::testdata::write_zip(p, afm::testdata::jpk_entries(kTruth, kCurve));
  fs::resize_file(p, fs::file_size(p) / 2);
  expect_error(p, {}, {"truncated or damaged", "zip"});
}

TEST(ImportErrors, ZipWithoutJpkHeader) {
  const fs::path p = dir() / "other.jpk-force";
  afm::testdata::write_zip(p, {{"readme.txt", "hello"}});
  expect_error(p, {}, {"missing entry 'header.properties'"});
}

TEST(ImportErrors, JpkChannelShorterThanItsPoints) {
  auto e = afm::testdata::jpk_entries(kTruth, kCurve);
  for (auto& x : e)
    if (x.name == "segments/0/channels/vDeflection.dat") x.data.resize(x.data.size() - 10);
  const fs::path p = dir() / "short.jpk-force";
  afm::testdata::write_zip(p, e);
  expect_error(p, {}, {"channel vDeflection", "segments/0/channels/vDeflection.dat", "1190 bytes; 600 points of 2 bytes expected"});
}

TEST(ImportErrors, JpkWithoutDeflectionChannel) {
  auto e = afm::testdata::jpk_entries(kTruth, kCurve);
  for (auto& x : e)
    if (x.name == "segments/0/segment-header.properties") {
      const auto at = x.data.find("channel.vDeflection.data.type=short\n");
      x.data.erase(at, std::string("channel.vDeflection.data.type=short\n").size());
    }
  const fs::path p = dir() / "nodefl.jpk-force";
  afm::testdata::write_zip(p, e);
  expect_error(p, {}, {"missing channel vDeflection", "segments/0/segment-header.properties"});
}

TEST(ImportErrors, JpkUnknownEncoder) {
  auto e = afm::testdata::jpk_entries(kTruth, kCurve);
  for (auto& x : e)
    if (x.name == "shared-data/header.properties") {
      const std::string from = "encoder.type=signedshort";
      x.data.replace(x.data.find(from), from.size(), "encoder.type=bcd");
    }
  const fs::path p = dir() / "enc.jpk-force";
  afm::testdata::write_zip(p, e);
  expect_error(p, {}, {"data type 'bcd'", "allowed: signedshort"});
}

TEST(ImportErrors, MissingSensitivityNamesOption) {
  expect_error(file("nova.txt", afm::testdata::ntmdt_text(kTruth, kCurve, 0.03)), with_k(), {"no sensitivity", "--sensitivity m/V"});
}

TEST(ImportErrors, MissingSpringConstantNamesOption) {
  expect_error(file("defl.csv", "height_nm,deflection_nm\n" + rows(30)), {},
               {"no spring constant", "to compute the force from the deflection", "--spring-constant N/m"});
}

TEST(ImportErrors, TabWithoutForceColumn) {
  expect_error(file("noforce.tab", "# BEGIN METADATA\n# {\"spring constant\": 0.05}\n# END METADATA\n# height (piezo)\ttime\n1e-6\t0\n"),
               {}, {"line 4", "missing column 'force'"});
}

TEST(ImportErrors, TabMetadataNotJson) {
  expect_error(file("badjson.tab", "# afmformats 0.18\n# BEGIN METADATA\n# {\"spring constant\": 0.05,,}\n# END METADATA\n# force\theight (piezo)\n1e-9\t1e-6\n"),
               {}, {"line 3", "metadata is not valid JSON"});
}

TEST(ImportErrors, NonNumericCell) {
  std::string text = "height_nm,force_nN\n" + rows(5) + "1.5,abc\n" + rows(20);
  expect_error(file("text.csv", text), {}, {"line 7", "column 2", "non-numeric cell 'abc'", "allowed: a number"});
}

TEST(ImportErrors, NaNCell) {
  std::string text = "height_nm,force_nN\n" + rows(3) + "nan,1.0\n" + rows(20);
  expect_error(file("nan.csv", text), {}, {"line 5", "column 1", "NaN cell"});
}

TEST(ImportErrors, TooFewPoints) {
  expect_error(file("few.csv", "height_nm,force_nN\n" + rows(4)), {}, {"too few points: 4", "at least 10"});
}

TEST(ImportErrors, RaggedRow) {
  std::string text = "height_nm,force_nN\n" + rows(5) + "1.0,2.0,3.0\n" + rows(20);
  expect_error(file("ragged.csv", text), {}, {"line 7", "3 cells; allowed: 2"});
}

TEST(ImportErrors, ColumnWithoutUnit) {
  expect_error(file("nounit.csv", "height_nm,force\n" + rows(20)), {}, {"line 1", "column 2", "column 'force': no unit", "nN"});
}

TEST(ImportErrors, ColumnUnitOfWrongDimension) {
  expect_error(file("dim.csv", "height_nm,force_nm\n" + rows(20)), {}, {"column 2", "unit nm is not a force", "allowed"});
}

TEST(ImportErrors, NoHeightColumn) {
  expect_error(file("noheight.csv", "time_s,force_nN\n" + rows(20)), {}, {"missing column: no height"});
}

TEST(ImportErrors, NtmdtWrongColumnCount) {
  afm::io::ImportOptions o = with_k();
  o.sensitivity = 0.03;
  o.format = "ntmdt";
  expect_error(file("nova2.txt", "1,0\t2,0\n1,5\t2,5\n"), o, {"line 1", "2 tab-separated cells; allowed: 3"});
}

TEST(ImportErrors, WorkshopWithoutColumnLine) {
  expect_error(file("ws.csv", "Force-Distance Curve\nDate:\t1 January 2026\nMode:\tSingle\n\n"), {}, {"no column line", "Extend Z-Sense(nm)"});
}

TEST(ImportErrors, WorkshopBadCalibrationValue) {
  expect_error(file("wsgain.csv", "Force-Distance Curve\nLight Lever Gain, mV/nm:\tabc\nExtend Z-Sense(nm),Extend Force(nN)\n" + rows(20)),
               {}, {"line 2", "Light Lever Gain, mV/nm", "allowed: a number > 0"});
}

TEST(ImportErrors, JpkTextUnitsDoNotMatchColumns) {
  expect_error(file("jpk.txt", "# TEXT EXPORT\n# segmentIndex: 0\n# segment: extend\n# columns: height vDeflection time\n# units: m N\n1e-6 1e-9 0\n"),
               {}, {"line 5", "'# units:' names 2 units for 3 columns"});
}

TEST(ImportErrors, BadSegmentValue) {
  std::string text = "segment,height_nm,force_nN\n";
  for (int i = 0; i < 20; ++i) text += (i == 7 ? "maybe" : "0") + std::string(",") + std::to_string(100 - i) + ",0.5\n";
  expect_error(file("seg.csv", text), {}, {"line 9", "column 1", "segment 'maybe'", "allowed: 0, 1"});
}

TEST(ImportErrors, BinaryInTextFormat) {
  afm::io::ImportOptions o;
  o.format = "plain";
  expect_error(file("bin.csv", std::string("height_nm,force_nN\n1,2\0\n", 24)), o, {"binary content"});
}

TEST(ImportErrors, NoContactInApproach) {
  std::vector<double> h, f;
  for (int i = 0; i < 200; ++i) h.push_back(2e-6 - 1e-9 * i), f.push_back(1e-12 * ((i * 7919) % 13 - 6));
  try {
    afm::analysis::baseline_and_contact(h, f, 0.05, {});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no contact found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--contact-point"), std::string::npos) << e.what();
  }
}

TEST(ImportErrors, HeaderKeysTheReadersUseThemselves) {
  // '# ignored_columns:' and '# segments:' in a file's header once made nlohmann::json throw.
  std::string plain = "# ignored_columns: 0.05\nheight (um),force_nN,extra\n";
  for (int i = 0; i < 12; ++i) plain += std::to_string(1.0 - 0.01 * i) + "," + std::to_string(i < 4 ? 0.0 : 0.1 * i) + ",x\n";
  const auto c = afm::io::read_force_file(file("reserved.csv", plain), {});
  EXPECT_EQ(c.header["ignored_columns"][0], "extra");
  std::string txt = "# TEXT EXPORT\n# segments: 2\n# segmentIndex: 0\n# segment: extend\n# columns: height vDeflection\n# units: m N\n";
  for (int i = 0; i < 12; ++i) txt += std::to_string(1e-6 - 1e-8 * i) + " " + std::to_string(i < 4 ? 0.0 : 1e-10 * i) + "\n";
  const auto t = afm::io::read_force_file(file("reserved.txt", txt), with_k());
  EXPECT_TRUE(t.header["segments"].is_object());
}

TEST(ImportErrors, FlippedForceSign) {
  std::vector<double> h(kCurve.height.begin(), kCurve.height.begin() + kTruth.approach), f;
  for (std::size_t i = 0; i < kTruth.approach; ++i) f.push_back(-kCurve.force[i]);
  try {
    afm::analysis::baseline_and_contact(h, f, kTruth.k, {});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sign flipped"), std::string::npos) << e.what();
  }
}

} // namespace
