#pragma once
// Shared pieces of the text-format readers: lines, cells, numbers, unit suffixes, errors
// that name file, line and column.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/force_curve.hpp"

namespace afm::io::detail {

struct TextFile {
  std::string path;               ///< as messages name it
  std::vector<std::string> lines; ///< without line ends (LF, CRLF or CR)
};

/// The whole file; throws ImportError if it cannot be read or holds a NUL byte (binary).
TextFile read_text_file(const std::filesystem::path& path);

/// "FILE: line L, column C: WHAT" (line/column left out when 0).
[[noreturn]] void fail(const std::string& path, std::size_t line, std::size_t column,
                       const std::string& what);

std::string_view trim(std::string_view s);
std::vector<std::string_view> split(std::string_view s, char sep);
std::vector<std::string_view> split(std::string&&, char) = delete; ///< the views would dangle
/// Split at runs of spaces and tabs.
std::vector<std::string_view> split_ws(std::string_view s);
std::vector<std::string_view> split_ws(std::string&&) = delete;
bool starts_with_ci(std::string_view s, std::string_view prefix);
std::string lower(std::string_view s);

/// A number in `cell`, with `decimal` as the decimal mark. Throws ImportError naming the
/// place for an empty or non-numeric cell and for NaN or infinity.
double parse_number(std::string_view cell, const std::string& path, std::size_t line,
                    std::size_t column, char decimal = '.');
/// As parse_number, or nullopt when the cell does not hold a number.
std::optional<double> try_number(std::string_view cell, char decimal = '.');

enum class Quantity { Length, Force, Time, Voltage, None };
struct UnitSuffix {
  std::string name;  ///< the column name without the unit, lower case, separators as spaces
  std::string unit;  ///< as written ("nm"); empty when none
  Quantity quantity = Quantity::None;
  double si = 1.0;   ///< the unit's size in SI
};
/// Splits "force_nN", "Height (um)", "time [s]", "Extend Z-Sense(nm)" into name and unit.
/// An unknown unit leaves the whole text as the name.
UnitSuffix split_unit(std::string_view header);
std::string_view quantity_name(Quantity q);
/// "m, mm, um, nm, pm" for Length, etc.
std::string allowed_units(Quantity q);

/// Rows from the file's segment column or, without one, approach up to the height's extreme
/// and retract after it; fills curve.segments with point counts and names. With `names` (the
/// file's segment i is named names[i]) segments are renumbered by role: the first extend or
/// approach 0, the first retract 1, the others (pauses) 2, 3, ... in file order.
void assign_segments(ForceCurve& curve, const std::vector<std::string>& names = {});

} // namespace afm::io::detail
