// AFM Workshop force-distance CSV: a "Key: value" preamble (Force-Distance Curve, Date:, ...,
// Light Lever Gain, mV/nm:, Force Constant, nN/nm:; 1.000000 there means "not set"), then
// Extend Z-Sense(nm),Extend T-B(V)|Extend Force(nN),Retract Z-Sense(nm),Retract ... rows.
// Height (measured) = -Z-sense.
#include "io/import_formats.hpp"
#include "io/import_text.hpp"

namespace afm::io::detail {

namespace {

struct Column {
  int segment = -1; ///< 0 extend, 1 retract
  enum Kind { ZSense, Volts, Force, Other } kind = Other;
};

Column classify(std::string_view name) {
  Column c;
  const std::string n = lower(trim(name));
  if (n.starts_with("extend")) c.segment = 0;
  else if (n.starts_with("retract")) c.segment = 1;
  if (n.ends_with("z-sense(nm)")) c.kind = Column::ZSense;
  else if (n.ends_with("t-b(v)")) c.kind = Column::Volts;
  else if (n.ends_with("force(nn)")) c.kind = Column::Force;
  return c;
}

} // namespace

ForceCurve read_workshop(const std::filesystem::path& path, const ImportOptions& o) {
  const TextFile t = read_text_file(path);
  ForceCurve c;
  std::optional<double> file_k, file_s;
  std::size_t header = 0;
  for (std::size_t i = 0; i < t.lines.size(); ++i) {
    const std::string_view l = trim(t.lines[i]);
    if (lower(l).find("z-sense") != std::string::npos && l.find(',') != std::string_view::npos) {
      header = i + 1;
      break;
    }
    const auto colon = l.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string key(trim(l.substr(0, colon)));
    const std::string_view val = trim(l.substr(colon + 1));
    c.header[key] = try_number(val) ? nlohmann::json(*try_number(val)) : nlohmann::json(std::string(val));
    if (key == "Light Lever Gain, mV/nm" || key == "Force Constant, nN/nm") {
      const auto v = try_number(val);
      if (!v || !(*v > 0)) fail(t.path, i + 1, colon + 2, "'" + std::string(val) + "' for " + key + "; allowed: a number > 0");
      if (*v != 1.0) {
        if (key[0] == 'L') file_s = 1e-6 / *v;
        else file_k = *v;
      }
    }
  }
  if (header == 0)
    fail(t.path, 0, 0, "no column line; allowed: Extend Z-Sense(nm),Extend Force(nN) or Extend T-B(V),Retract Z-Sense(nm),...");
  const auto names = split(t.lines[header - 1], ',');
  std::vector<Column> cols;
  int z[2] = {-1, -1}, f[2] = {-1, -1};
  bool volts = false;
  for (std::size_t j = 0; j < names.size(); ++j) {
    cols.push_back(classify(names[j]));
    const Column& col = cols.back();
    if (col.segment < 0) continue;
    if (col.kind == Column::ZSense) z[col.segment] = static_cast<int>(j);
    if (col.kind == Column::Volts || col.kind == Column::Force) f[col.segment] = static_cast<int>(j);
    volts = volts || col.kind == Column::Volts;
  }
  if (z[0] < 0) fail(t.path, header, 0, "missing column 'Extend Z-Sense(nm)'");
  if (f[0] < 0) fail(t.path, header, 0, "missing column 'Extend Force(nN)' or 'Extend T-B(V)'");
  double volts_to_newton = 0;
  if (volts) {
    const double s = require_sensitivity(t.path, o, file_s, "to convert T-B(V) to deflection (the preamble's Light Lever Gain, mV/nm is not set)");
    const double k = require_spring_constant(t.path, o, file_k, "to convert T-B(V) to force (the preamble's Force Constant, nN/nm is not set)");
    volts_to_newton = s * k;
  }
  std::vector<double> h[2], F[2];
  for (std::size_t i = header; i < t.lines.size(); ++i) {
    const std::string_view l = trim(t.lines[i]);
    if (l.empty()) continue;
    const auto cells = split(l, ',');
    if (cells.size() != names.size())
      fail(t.path, i + 1, 0, std::to_string(cells.size()) + " cells; allowed: " + std::to_string(names.size()) + " (one per column name)");
    for (int s = 0; s < 2; ++s) {
      if (z[s] < 0 || f[s] < 0) continue;
      if (trim(cells[z[s]]).empty() && trim(cells[f[s]]).empty() && s == 1) continue;
      h[s].push_back(-1e-9 * parse_number(cells[z[s]], t.path, i + 1, z[s] + 1));
      const double v = parse_number(cells[f[s]], t.path, i + 1, f[s] + 1);
      F[s].push_back(cols[f[s]].kind == Column::Volts ? v * volts_to_newton : v * 1e-9);
    }
  }
  for (int s = 0; s < 2; ++s) {
    c.height_measured.insert(c.height_measured.end(), h[s].begin(), h[s].end());
    c.force.insert(c.force.end(), F[s].begin(), F[s].end());
    c.segment.insert(c.segment.end(), h[s].size(), s);
  }
  if (volts) {
    c.spring_constant = o.spring_constant ? o.spring_constant : file_k;
    c.sensitivity = o.sensitivity ? o.sensitivity : file_s;
  } else {
    recalibrate(c, t.path, file_k, file_s, o);
  }
  assign_segments(c, {"extend", "retract"});
  return c;
}

} // namespace afm::io::detail
