#pragma once
// The grid of a sweep: one axis per `--vary KEY=RANGE`, the points their Cartesian product in
// grid order (the first axis slowest, the last fastest: point i of a 3 x 4 grid has axis 0 at
// i / 4 and axis 1 at i % 4).
//
// RANGE is START:STOP:N (N values evenly spaced, both ends included), START:STOP:N:log (evenly
// spaced in the logarithm; both ends > 0), or v1,v2,... (the values as listed); one value alone
// is a list of one. Values take the key's units as a case file writes them ("50 nm",
// "1e-16 N*m") or bare SI numbers; a group (sim/sweep_groups.hpp) takes bare numbers.
// KEY is a case key (sim/case_keys.hpp, section prefixes accepted) or a group.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "model/case.hpp"

namespace afm::sim {

struct SweepAxis {
  std::string key;            ///< canonical: "youngs_modulus", "cantilever.w0", "w0", "kb_hat"
  bool group = false;         ///< a dimensionless group of sweep_groups()
  std::string range;          ///< RANGE as typed
  std::string spacing;        ///< "linear", "log" or "list"
  std::vector<double> values; ///< SI (groups: dimensionless)
};

/// Parses one `--vary` text. Throws std::invalid_argument "--vary TEXT: ..." saying what is
/// wrong and what is allowed (the syntax, the keys and groups, N >= 1, positive log ends, units).
SweepAxis parse_axis(std::string_view text);

/// Parses an `--at` text, Delta_C values such as "50nm,100nm" (lengths, SI without a unit);
/// empty text: none. Throws std::invalid_argument "--at TEXT: ..." for an empty item or a bad
/// length.
std::vector<double> parse_at_list(const std::string& text);

/// Upper bounds, so a typo cannot ask for a billion curves.
inline constexpr std::size_t kMaxAxisValues = 100000, kMaxSweepPoints = 1000000;

struct SweepGrid {
  std::vector<SweepAxis> axes;
  std::size_t size() const;
  /// The values of point `index`, one per axis.
  std::vector<double> values(std::size_t index) const;
};

/// The grid over `axes` for `base`. Throws std::invalid_argument when there is no axis, two
/// axes set the same case input (kb_hat and bending_modulus; w0 and cantilever.w0), the grid is
/// larger than kMaxSweepPoints, or an axis does not apply to the case.
SweepGrid make_grid(std::vector<SweepAxis> axes, const model::Case& base);

/// The case inputs an axis writes, both walls spelled out.
std::vector<std::string> axis_inputs(const model::Case& base, const SweepAxis& axis);

/// `base` with point `index`'s values: case keys first (in axis order), then groups, so a group
/// holds its value whatever the keys did to chi or R0. Throws std::invalid_argument naming the
/// point, the key and the value when a value breaks the key's rule.
model::Case point_case(const model::Case& base, const SweepGrid& grid, std::size_t index);

} // namespace afm::sim
