// `--range FROM:TO`, the Delta_C limits of the fitted rows (analysis/fit.hpp).
#include <cctype>
#include <stdexcept>

#include "analysis/fit.hpp"
#include "io/import_text.hpp"
#include "io/units.hpp"

namespace afm::analysis {
namespace {

/// The unit written after the number ("nm" of "150nm"), empty for a bare number.
std::string unit_of(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.' || text[i] == '+' ||
                             text[i] == '-' || ((text[i] == 'e' || text[i] == 'E') && i > 0 && i + 1 < text.size() &&
                                                (std::isdigit(static_cast<unsigned char>(text[i + 1])) ||
                                                 text[i + 1] == '-' || text[i + 1] == '+'))))
    ++i;
  return std::string(io::detail::trim(text.substr(i)));
}

} // namespace

DeltaRange parse_range(const std::string& text, const std::string& option) {
  const std::string allowed = "allowed: FROM:TO with lengths, e.g. 0:150nm, 20nm:1.5um, :150nm (from the first row), "
                              "-10nm: (to the last); a bare number takes the other end's unit, else metres";
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
    throw std::invalid_argument(option + " " + text + ": " + allowed);
  const std::string_view a = io::detail::trim(std::string_view(text).substr(0, colon));
  const std::string_view b = io::detail::trim(std::string_view(text).substr(colon + 1));
  if (a.empty() && b.empty()) throw std::invalid_argument(option + " " + text + ": both ends empty; " + allowed);
  const bool a_bare = !a.empty() && io::detail::try_number(a).has_value();
  const bool b_bare = !b.empty() && io::detail::try_number(b).has_value();
  auto end = [&](std::string_view side, bool bare, std::string_view other, bool other_bare) -> std::optional<double> {
    if (side.empty()) return std::nullopt;
    std::string t(side);
    if (bare && !other.empty() && !other_bare) t += " " + unit_of(other);
    try {
      return io::parse_quantity(t, io::Dimension::Length, option);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(e.what()) + " (in " + option + " " + text + "; " + allowed + ")");
    }
  };
  DeltaRange r;
  r.from = end(a, a_bare, b, b_bare);
  r.to = end(b, b_bare, a, a_bare);
  if (r.from && r.to && !(*r.from < *r.to))
    throw std::invalid_argument(option + " " + text + ": FROM must be below TO (an empty range)");
  return r;
}

} // namespace afm::analysis
