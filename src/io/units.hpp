#pragma once
// Quantities with units, as case files write them: "2.1 um", "252 MPa", "5.8e-16 N*m".
// The one place where unit symbols are known; everything behind it works in SI.
#include <string>
#include <string_view>

namespace afm::io {

/// The physical dimensions a case-file quantity can have.
enum class Dimension {
  Length,        ///< m
  Pressure,      ///< Pa (also Young's modulus)
  Tension,       ///< N/m = J/m^2 (area dilatation modulus, surface tension, w0)
  Energy,        ///< J = N m (bending modulus, Hamaker constant)
  Force,         ///< N
  Dimensionless, ///< a bare number
  Compliance,    ///< m^3/Pa (a volume per pressure: the drainage compliance of docs/effects.md)
  Time,          ///< s (the run's time budget)
};

/// How messages name a dimension, e.g. "a length".
std::string_view dimension_name(Dimension d);

/// Every unit symbol accepted for `d` followed by the SI fallback, e.g.
/// "a length takes m, cm, mm, um, nm, pm or a bare number in metres".
std::string accepted_units(Dimension d);

/// Parses `text`, a number optionally followed by a unit symbol of dimension `expected`,
/// into SI. A bare number is taken as SI. Whitespace around the number and the unit is
/// ignored; "N m", "N*m" and "N·m" are the same unit, and "µm", "μm" and "um" too.
///
/// `key` names the value in messages, e.g. `case file x.toml: [shell] radius`.
/// Throws std::invalid_argument, naming `key`, `text` and the accepted units, when the
/// number does not parse or is not finite, the unit is unknown, or the unit has another
/// dimension than `expected`.
double parse_quantity(std::string_view text, Dimension expected, std::string_view key);

} // namespace afm::io
