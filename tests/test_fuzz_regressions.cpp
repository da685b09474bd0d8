// Regression tests for what the fuzz targets of fuzz/ check (scripts/fuzz.sh, docs/robustness.md
// "Fuzzing"): each input that broke a target's contract, inline, with what it must give now.
// The contracts: a parser either returns finite values or throws its documented exception
// (std::invalid_argument for case files and units, std::runtime_error for the crosscheck CSV).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <typeinfo>
#include <utility>

#include "analysis/curve_compare.hpp"
#include "io/case_file.hpp"
#include "io/units.hpp"
#if __has_include("io/force_curve.hpp")
#include "io/force_curve.hpp"
#define AFM_HAVE_IMPORTERS 1
#endif

namespace {

using afm::io::Dimension;
using afm::io::parse_quantity;

/// The message `f` throws as `E`; fails the test when it returns or throws something else.
template <class E, class F> std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw another exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "accepted the input";
  return "";
}

// --- units (fuzz_units) ------------------------------------------------------------------

// A finite number times its unit's SI factor can overflow: "1e300 GPa" was 1e309 Pa = inf,
// returned as a value although units.hpp promises only finite numbers (the fuzz target's
// invariant; the case file then had ambient_pressure = inf).
TEST(FuzzRegressions, UnitOverflowToInfinityIsRejected) {
  for (const char* text : {"1e300 GPa", "-1e300 GPa", "1.7e308 atm", "1e306 kPa"}) {
    const std::string m = message_of<std::invalid_argument>([&] {
      parse_quantity(text, Dimension::Pressure, "case file x.toml: [fluid] ambient_pressure");
    });
    EXPECT_NE(m.find("[fluid] ambient_pressure"), std::string::npos) << m;
    EXPECT_NE(m.find("not a finite double"), std::string::npos) << m;
  }
  // Still finite after scaling: accepted, scaled exactly.
  EXPECT_DOUBLE_EQ(parse_quantity("1e299 GPa", Dimension::Pressure, "k"), 1e308);
  EXPECT_DOUBLE_EQ(parse_quantity("1.7e308 m", Dimension::Length, "k"), 1.7e308);
}

// --- case files (fuzz_case_file) ---------------------------------------------------------

const std::string kCase = R"(
[shell]
radius = 2.0e-6
youngs_modulus = "1 GPa"
thickness = "20 nm"

[fluid]
ambient_pressure = "101325 Pa"

[cantilever]
w0 = "1e-5 N/m"
delta_a = "10 nm"

[run]
max_deformation = "80 nm"
)";

std::string with(const std::string& from, const std::string& to) {
  std::string text = kCase;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// TOML's bare inf and nan are floating-point values that skipped the unit parser's finiteness
// check: `radius = inf` was accepted (the fuzz target's invariant "an accepted case holds only
// finite numbers"; issue 15 item 3). Each must be rejected naming the key and the value.
TEST(FuzzRegressions, BareTomlInfAndNanAreRejected) {
  EXPECT_NO_THROW(afm::io::parse_case(kCase, "fuzz.toml"));
  for (const auto& [from, to, key] :
       {std::tuple{"radius = 2.0e-6", "radius = inf", "[shell] radius = inf"},
        std::tuple{"radius = 2.0e-6", "radius = +inf", "[shell] radius = inf"},
        std::tuple{"ambient_pressure = \"101325 Pa\"", "ambient_pressure = inf",
                   "[fluid] ambient_pressure = inf"},
        std::tuple{"max_deformation = \"80 nm\"", "max_deformation = inf",
                   "[run] max_deformation = inf"},
        std::tuple{"w0 = \"1e-5 N/m\"", "w0 = inf", "[cantilever] w0 = inf"},
        std::tuple{"delta_a = \"10 nm\"", "delta_a = nan", "[cantilever] delta_a = nan"},
        std::tuple{"max_deformation = \"80 nm\"", "max_deformation = \"80 nm\"\nsnapshots = [inf]",
                   "[run] snapshots[0] = inf"}}) {
    const std::string text = with(from, to); // (clang 14 cannot capture structured bindings)
    const std::string m =
        message_of<std::invalid_argument>([&] { afm::io::parse_case(text, "fuzz.toml"); });
    EXPECT_NE(m.find("case file fuzz.toml: " + std::string(key)), std::string::npos) << m;
    EXPECT_NE(m.find("finite"), std::string::npos) << m;
  }
}

// The unit overflow above, through a case file: ambient_pressure = "1e300 GPa".
TEST(FuzzRegressions, CaseFileQuantityOverflowIsRejected) {
  const std::string m = message_of<std::invalid_argument>([&] {
    afm::io::parse_case(with("\"101325 Pa\"", "\"1e300 GPa\""), "fuzz.toml");
  });
  EXPECT_NE(m.find("[fluid] ambient_pressure"), std::string::npos) << m;
}

// --- crosscheck --against CSV (fuzz_force_csv) -------------------------------------------

// The reader's contract as the fuzz target checks it, on the edge cases its corpus covers:
// CR line ends, a header only, values that overflow, non-numbers.
TEST(FuzzRegressions, ForceCsvEdgeCases) {
  const auto dir = std::filesystem::temp_directory_path() / "afm_fuzz_regressions";
  std::filesystem::create_directories(dir);
  auto read = [&](const std::string& name, const std::string& text) {
    const auto p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return afm::analysis::read_force_csv(p.string());
  };
  const auto c = read("crlf.csv", "Deformation (nm),Force (nN)\r\n20,2\r\n10,1\r\n");
  ASSERT_EQ(c.delta_c.size(), 2u);
  EXPECT_DOUBLE_EQ(c.delta_c[0], 10e-9); // sorted
  EXPECT_DOUBLE_EQ(c.force[1], 2e-9);
  EXPECT_THROW(read("header.csv", "Deformation (nm),Force (nN)\n"), std::runtime_error);
  EXPECT_THROW(read("huge.csv", "Deformation (nm),Force (nN)\n1e999,1\n"), std::runtime_error);
  EXPECT_THROW(read("nan.csv", "Deformation (nm),Force (nN)\nnan,1\n"), std::runtime_error);
  EXPECT_THROW(read("short.csv", "Deformation (nm),Force (nN)\n1\n"), std::runtime_error);
  EXPECT_THROW(read("empty.csv", ""), std::runtime_error);
  std::filesystem::remove_all(dir);
}

// --- data importers (fuzz_import_<format>) ----------------------------------------------

#ifdef AFM_HAVE_IMPORTERS
/// Writes `text` to a file named `name` in a fresh folder and reads it as `format`.
afm::io::ForceCurve import_text(const std::string& name, const std::string& text,
                                const std::string& format) {
  const auto dir = std::filesystem::temp_directory_path() / "afm_fuzz_regressions_import";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  afm::io::ImportOptions o;
  o.format = format;
  return afm::io::read_force_file(p, o);
}

/// True when reading `text` as `format` either succeeds or throws io::ImportError, the one
/// exception read_force_file() documents; fails the test with the other exception's message.
bool only_import_error(const std::string& name, const std::string& text,
                       const std::string& format) {
  try {
    import_text(name, text, format);
  } catch (const afm::io::ImportError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << "read_force_file threw a " << typeid(e).name() << ": " << e.what();
    return false;
  }
  return true;
}

// fuzz_import_plain, crash-491d8b27: a "# key: value" comment whose key is one the reader uses
// itself, "ignored_columns", made the header entry a number; the first column the reader
// ignores then push_back()ed onto it and nlohmann::json threw type_error.308 ("cannot use
// push_back() with number"), an exception no caller expects (src/io/import_plain.cpp; fixed
// in 57a6a12).
TEST(FuzzRegressions, PlainCsvHeaderKeyIgnoredColumns) {
  std::string text = "# ignored_columns: 0.05\nheight (um),force_nN,extra\n";
  for (int i = 0; i < 12; ++i)
    text += std::to_string(1.0 - 0.01 * i) + "," + std::to_string(i < 4 ? 0.0 : 0.1 * i) + ",x\n";
  EXPECT_TRUE(only_import_error("ignored_columns.csv", text, "plain"));
}

// fuzz_import_plain, crash-8cd1a0d0 (UBSan): a segment cell of 1e11 reached
// static_cast<int>(1e11), undefined behaviour (float-cast-overflow) in segment_value
// (src/io/import_plain.cpp:48); import_tab.cpp:81 had the same test. Both readers now check the
// range (segment numbers up to 1e6) before the cast.
TEST(FuzzRegressions, SegmentNumberBeyondIntIsRejected) {
  std::string plain = "height (um),force_nN,segment\n", tab = "# force\theight (piezo)\tsegment\n";
  for (int i = 0; i < 12; ++i) {
    const std::string seg = i == 5 ? "1e11" : "0";
    plain += std::to_string(1.0 - 0.01 * i) + "," + std::to_string(0.1 * i) + "," + seg + "\n";
    tab += std::to_string(1e-10 * i) + "\t" + std::to_string(1e-6 - 1e-8 * i) + "\t" + seg + "\n";
  }
  EXPECT_THROW(import_text("segment.csv", plain, "plain"), afm::io::ImportError);
  EXPECT_THROW(import_text("segment.tab", tab, "tab"), afm::io::ImportError);
}

// fuzz_import_tab, crash-3b026e4a (15:29 UTC, 23,561 executions of a 1e6 run): a metadata number
// past the double range ("sensitivity": 4.0e029618) made nlohmann::json throw out_of_range (406),
// which the .tab reader, catching parse_error only, let escape.
TEST(FuzzRegressions, TabMetadataNumberOverflowIsAnImportError) {
  std::string tab = "# BEGIN METADATA\n# {\"sensitivity\": 4.0e029618}\n# END METADATA\n# force\theight (piezo)\n";
  for (int i = 0; i < 12; ++i) tab += std::to_string(1e-10 * i) + "\t" + std::to_string(1e-6 - 1e-8 * i) + "\n";
  EXPECT_THROW(import_text("overflow.tab", tab, "tab"), afm::io::ImportError);
}
#endif

} // namespace
