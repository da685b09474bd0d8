// libFuzzer target: the unit parser, io::parse_quantity ("2.1 um" -> 2.1e-6).
// The first input byte picks the expected Dimension, the rest is the text.
//
// The contract checked (units.hpp): any text either gives a finite number or throws
// std::invalid_argument, whose message names the key; a text that parses as a bare number
// gives exactly that number; dimension_name() and accepted_units() are never empty.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "io/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using afm::io::Dimension;
  if (size == 0) return 0;
  constexpr Dimension kDims[] = {Dimension::Length, Dimension::Pressure,      Dimension::Tension,
                                 Dimension::Energy, Dimension::Force,         Dimension::Dimensionless,
                                 Dimension::Compliance, Dimension::Time};
  const Dimension d = kDims[data[0] % (sizeof kDims / sizeof kDims[0])];
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  FUZZ_CHECK(!afm::io::dimension_name(d).empty(), "empty dimension name");
  FUZZ_CHECK(!afm::io::accepted_units(d).empty(), "empty list of accepted units");
  constexpr std::string_view kKey = "case file fuzz.toml: [shell] radius";
  double x = 0;
  try {
    x = afm::io::parse_quantity(text, d, kKey);
  } catch (const std::invalid_argument& e) {
    FUZZ_CHECK(std::strstr(e.what(), kKey.data()) != nullptr, "message does not name the key");
    return 0;
  }
  FUZZ_CHECK(std::isfinite(x), "parse_quantity accepted a text and gave a non-finite number");
  // A bare number (no unit, no blanks) is read in SI, unchanged.
  double bare = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), bare);
  if (ec == std::errc() && end == text.data() + text.size())
    FUZZ_CHECK(x == bare, "a bare number did not come back unchanged");
  return 0;
}
