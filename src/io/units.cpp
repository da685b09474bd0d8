// Unit symbols and the parsing of "number unit" quantities (see units.hpp).
#include "io/units.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace afm::io {
namespace {

/// One accepted unit symbol: its dimension and its size in SI.
struct Unit {
  std::string_view symbol;
  Dimension dimension;
  double si;
};

using enum Dimension;

/// Every accepted symbol, in the canonical spelling unit_symbol() produces.
/// Within a dimension, the order is the order messages list them in.
// clang-format off
constexpr Unit kUnits[] = {
    {"m", Length, 1.0}, {"cm", Length, 1e-2}, {"mm", Length, 1e-3}, {"um", Length, 1e-6},
    {"nm", Length, 1e-9}, {"pm", Length, 1e-12},
    {"Pa", Pressure, 1.0}, {"kPa", Pressure, 1e3}, {"MPa", Pressure, 1e6},
    {"GPa", Pressure, 1e9}, {"bar", Pressure, 1e5}, {"atm", Pressure, 101325.0},
    {"N/m", Tension, 1.0}, {"mN/m", Tension, 1e-3}, {"uN/m", Tension, 1e-6},
    {"J/m^2", Tension, 1.0}, {"mJ/m^2", Tension, 1e-3},
    {"N*m", Energy, 1.0}, {"J", Energy, 1.0}, {"pJ", Energy, 1e-12}, {"fJ", Energy, 1e-15},
    {"aJ", Energy, 1e-18}, {"zJ", Energy, 1e-21},
    {"N", Force, 1.0}, {"mN", Force, 1e-3}, {"uN", Force, 1e-6}, {"nN", Force, 1e-9},
    {"pN", Force, 1e-12},
    {"m^3/Pa", Compliance, 1.0}, {"um^3/Pa", Compliance, 1e-18}, {"um^3/kPa", Compliance, 1e-21},
    {"s", Time, 1.0}, {"ms", Time, 1e-3}, {"min", Time, 60.0}, {"h", Time, 3600.0},
};
// clang-format on

/// The SI unit a bare number is read in, as messages spell it.
std::string_view si_name(Dimension d) {
  switch (d) {
  case Dimension::Length: return "metres";
  case Dimension::Pressure: return "pascals";
  case Dimension::Tension: return "N/m";
  case Dimension::Energy: return "joules (N m)";
  case Dimension::Force: return "newtons";
  case Dimension::Dimensionless: return "";
  case Dimension::Compliance: return "m^3/Pa";
  case Dimension::Time: return "seconds";
  }
  return "";
}

bool is_space(char c) { return c == ' ' || c == '\t'; }
bool is_operator(char c) { return c == '*' || c == '/' || c == '^'; }

std::string_view trim_view(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// The first character of `s` in ASCII ("u" for a micro sign, "*" for a middle dot) and
/// the number of bytes it takes in `s`.
std::pair<std::string_view, std::size_t> first_sign(std::string_view s) {
  for (auto [utf8, ascii] : {std::pair{"\u00b5", "u"},    // MICRO SIGN
                             std::pair{"\u03bc", "u"},    // GREEK SMALL LETTER MU
                             std::pair{"\u00b7", "*"}}) { // MIDDLE DOT
    if (s.starts_with(utf8)) return {ascii, std::string_view(utf8).size()};
  }
  return {s.substr(0, 1), 1};
}

/// The canonical spelling of a unit as written: micro signs become "u", a middle dot or
/// a space between two factors becomes "*", spaces around operators go ("N m" -> "N*m").
std::string unit_symbol(std::string_view written) {
  std::string out;
  bool blank = false; // blanks lie between the last character written and the next
  for (std::size_t i = 0; i < written.size();) {
    if (is_space(written[i])) {
      blank = !out.empty();
      ++i;
      continue;
    }
    const auto [sign, bytes] = first_sign(written.substr(i));
    if (blank && !is_operator(out.back()) && !is_operator(sign.front())) out += '*';
    out += sign;
    blank = false;
    i += bytes;
  }
  return out;
}

const Unit* find_unit(std::string_view symbol) {
  for (const Unit& u : kUnits)
    if (u.symbol == symbol) return &u;
  return nullptr;
}

[[noreturn]] void fail(std::string_view key, std::string_view text, std::string_view why,
                       Dimension expected) {
  throw std::invalid_argument(std::string(key) + " = \"" + std::string(text) +
                              "\": " + std::string(why) + "; " + accepted_units(expected));
}

} // namespace

std::string_view dimension_name(Dimension d) {
  switch (d) {
  case Dimension::Length: return "a length";
  case Dimension::Pressure: return "a pressure";
  case Dimension::Tension: return "a tension";
  case Dimension::Energy: return "an energy or moment";
  case Dimension::Force: return "a force";
  case Dimension::Dimensionless: return "a dimensionless number";
  case Dimension::Compliance: return "a volume compliance";
  case Dimension::Time: return "a time";
  }
  return "a quantity";
}

std::string accepted_units(Dimension d) {
  std::string out(dimension_name(d));
  if (d == Dimension::Dimensionless) return out + " takes a bare number only";
  out += " takes ";
  for (const Unit& u : kUnits)
    if (u.dimension == d) out += std::string(u.symbol) + ", ";
  out.replace(out.size() - 2, 2, " or a bare number in ");
  return out + std::string(si_name(d));
}

double parse_quantity(std::string_view text, Dimension expected, std::string_view key) {
  std::string_view rest = trim_view(text);
  if (rest.empty()) fail(key, text, "empty value", expected);
  if (rest.front() == '+') rest.remove_prefix(1);
  double number = 0.0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), number);
  if (ec == std::errc::invalid_argument) fail(key, text, "does not start with a number", expected);
  if (ec == std::errc::result_out_of_range || !std::isfinite(number))
    fail(key, text, "the number is not a finite double", expected);
  const std::string_view written = trim_view(rest.substr(end - rest.data()));
  if (written.empty()) return number;
  const std::string symbol = unit_symbol(written);
  const Unit* unit = find_unit(symbol);
  if (!unit) fail(key, text, "unknown unit \"" + std::string(written) + "\"", expected);
  if (unit->dimension != expected)
    fail(key, text,
         "unit \"" + std::string(written) + "\" measures " +
             std::string(dimension_name(unit->dimension)) + ", but this value is " +
             std::string(dimension_name(expected)),
         expected);
  const double si = number * unit->si;
  if (!std::isfinite(si)) fail(key, text, "the value in SI is not a finite double", expected);
  return si;
}

} // namespace afm::io
