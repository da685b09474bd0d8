// NT-MDT Nova text export: no header, tab-separated, decimal commas; columns height [nm],
// approach deflection signal DFL [nA], retract DFL [nA] on a shared height axis, the
// contact end first. Force = DFL * 1e-9 * sensitivity [m/A] * k. Constant padding at the
// start of a DFL column (an export artefact) is cut.
#include "io/import_formats.hpp"
#include "io/import_text.hpp"

namespace afm::io::detail {

namespace {

/// First row to keep: one before the first change of the column's value.
std::size_t first_varying(const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i] != v[0]) return i - 1;
  return v.size();
}

} // namespace

ForceCurve read_ntmdt(const std::filesystem::path& path, const ImportOptions& o) {
  const TextFile t = read_text_file(path);
  std::vector<double> z, app, ret;
  for (std::size_t i = 0; i < t.lines.size(); ++i) {
    const std::string_view l = trim(t.lines[i]);
    if (l.empty()) continue;
    const auto cells = split(l, '\t');
    if (cells.size() != 3)
      fail(t.path, i + 1, 0, std::to_string(cells.size()) + " tab-separated cells; allowed: 3 (height nm, approach DFL nA, retract DFL nA)");
    z.push_back(1e-9 * parse_number(cells[0], t.path, i + 1, 1, ','));
    app.push_back(1e-9 * parse_number(cells[1], t.path, i + 1, 2, ','));
    ret.push_back(1e-9 * parse_number(cells[2], t.path, i + 1, 3, ','));
  }
  const double s = require_sensitivity(t.path, o, std::nullopt, "to convert the DFL signal to deflection (NT-MDT text files carry no calibration; m per A of DFL)");
  const double k = require_spring_constant(t.path, o, std::nullopt, "to convert deflection to force (NT-MDT text files carry no calibration)");
  ForceCurve c;
  const std::size_t a0 = first_varying(app), r0 = first_varying(ret);
  if (a0 >= z.size()) fail(t.path, 0, 2, "the approach column is constant");
  for (std::size_t i = z.size(); i-- > a0;) {
    c.height_measured.push_back(z[i]);
    c.deflection.push_back(app[i] * s);
    c.segment.push_back(0);
  }
  for (std::size_t i = r0; i < z.size(); ++i) {
    c.height_measured.push_back(z[i]);
    c.deflection.push_back(ret[i] * s);
    c.segment.push_back(1);
  }
  c.spring_constant = k;
  c.sensitivity = s;
  assign_segments(c);
  return c;
}

} // namespace afm::io::detail
