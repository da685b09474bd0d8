#include "analysis/deformation_data.hpp"

#include <cmath>

#include "io/import_text.hpp"

namespace afm::analysis {
namespace {

using io::detail::Quantity;

char data_separator_of(std::string_view line) {
  if (line.find('\t') != std::string_view::npos) return '\t';
  if (line.find(';') != std::string_view::npos) return ';';
  return ',';
}

/// A first column that the plain importer reads as a height makes the file a force-distance
/// curve (import), not a force-deformation one.
bool height_like(const std::string& name) {
  for (const char* h : {"height", "piezo", "z", "distance", "extension", "displacement", "time", "segment", "tip position",
                        "z sense", "z sensor", "z piezo", "z position", "height piezo", "height measured"})
    if (name == h) return true;
  return false;
}

/// The two-column form, or nullopt when the file is not one (binary, more columns, a height).
std::optional<DeformationData> try_two_column(const std::filesystem::path& path) {
  if (path.extension() == ".jpk-force") return std::nullopt;
  io::detail::TextFile t;
  try {
    t = io::detail::read_text_file(path);
  } catch (const io::ImportError&) {
    return std::nullopt; // binary: an instrument archive
  }
  std::size_t first = 0;
  while (first < t.lines.size()) {
    const auto l = io::detail::trim(t.lines[first]);
    if (!l.empty() && l.front() != '#') break;
    ++first;
  }
  if (first == t.lines.size()) return std::nullopt;
  const std::string_view head = io::detail::trim(t.lines[first]);
  const char sep = data_separator_of(head);
  const auto cells = io::detail::split(head, sep);
  if (cells.size() != 2) return std::nullopt;
  DeformationData d;
  d.source = path.string();
  d.kind = "deformation-csv";
  double sx = 1, sf = 1;
  std::size_t body = first;
  const bool numeric = io::detail::try_number(cells[0]) && io::detail::try_number(cells[1]);
  if (!numeric) {
    const auto ux = io::detail::split_unit(cells[0]), uf = io::detail::split_unit(cells[1]);
    if (height_like(ux.name)) return std::nullopt;
    if (ux.quantity != Quantity::Length && ux.quantity != Quantity::None)
      io::detail::fail(t.path, first + 1, 1, "column '" + std::string(io::detail::trim(cells[0])) +
                       "' is not a length; allowed: Delta_C with a unit suffix _UNIT, (UNIT) or [UNIT] of " +
                       io::detail::allowed_units(Quantity::Length));
    if (uf.quantity != Quantity::Force && uf.quantity != Quantity::None)
      io::detail::fail(t.path, first + 1, 2, "column '" + std::string(io::detail::trim(cells[1])) +
                       "' is not a force; allowed: F with a unit suffix of " + io::detail::allowed_units(Quantity::Force));
    if (ux.quantity == Quantity::None) d.notes.push_back("column '" + std::string(io::detail::trim(cells[0])) + "' has no unit: read as metres");
    if (uf.quantity == Quantity::None) d.notes.push_back("column '" + std::string(io::detail::trim(cells[1])) + "' has no unit: read as newtons");
    sx = ux.si, sf = uf.si;
    body = first + 1;
  } else {
    d.notes.push_back("no column-name line: columns read as Delta_C [m], F [N]");
  }
  for (std::size_t i = body; i < t.lines.size(); ++i) {
    const auto l = io::detail::trim(t.lines[i]);
    if (l.empty() || l.front() == '#') continue;
    const auto row = io::detail::split(l, sep);
    if (row.size() != 2)
      io::detail::fail(t.path, i + 1, 0, std::to_string(row.size()) + " cells; allowed: 2 (Delta_C, force)");
    d.delta_c.push_back(sx * io::detail::parse_number(row[0], t.path, i + 1, 1));
    d.force.push_back(sf * io::detail::parse_number(row[1], t.path, i + 1, 2));
  }
  if (d.delta_c.size() < 5)
    io::detail::fail(t.path, 0, 0, std::to_string(d.delta_c.size()) + " rows; allowed: at least 5 (Delta_C, force)");
  std::size_t after = 0;
  for (double x : d.delta_c) after += x > 0;
  if (after < 3)
    io::detail::fail(t.path, 0, 0, "only " + std::to_string(after) + " rows with Delta_C > 0 (after the contact point); "
                     "allowed: at least 3 (is the first column the deformation, counted from the contact point?)");
  return d;
}

} // namespace

ContactOptions contact_options_for(const model::Case& c, const std::string& method, std::optional<double> height) {
  ContactOptions co;
  if (method == "fit") co.method = ContactMethod::PiecewiseFit;
  else if (method == "zero-force") co.method = ContactMethod::ZeroForce;
  else if (method == "auto")
    co.method = c.cantilever.potential == model::PotentialKind::AttractiveRepulsive && c.cantilever.w0 > 0
                    ? ContactMethod::ZeroForce : ContactMethod::PiecewiseFit;
  else throw std::invalid_argument("--contact-method " + method + ": allowed: auto, fit, zero-force");
  co.contact_height = height;
  return co;
}

DeformationData read_deformation_data(const std::filesystem::path& path, const model::Case& c,
                                      const DeformationOptions& o) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) io::detail::fail(path.string(), 0, 0, "no such file");
  if (o.import.format.empty())
    if (auto d = try_two_column(path)) return *d;
  const io::ForceCurve curve = io::read_force_file(path, o.import);
  const ContactResult r = baseline_and_contact(curve, contact_options_for(c, o.contact_method, o.contact_height));
  DeformationData d;
  d.source = path.string();
  d.kind = curve.format;
  d.delta_c = r.delta_c;
  d.force = r.force;
  d.noise = r.noise;
  d.spring_constant = curve.spring_constant;
  d.contact_uncertainty = r.contact_uncertainty;
  d.contact = {{"method", r.method},
               {"contact_height_m", r.contact_height},
               {"contact_uncertainty_m", r.contact_uncertainty},
               {"baseline_offset_N", r.baseline_offset},
               {"baseline_slope_N_per_m", r.baseline_slope},
               {"noise_N", r.noise}};
  return d;
}

} // namespace afm::analysis
