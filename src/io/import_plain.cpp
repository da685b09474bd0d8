// Plain CSV/TSV: '#' comment lines ("# key: value" kept as header keys), one line of column
// names with their units (force_nN, height (um), Deflection [nm], time_s, segment), rows.
// Comma, semicolon or tab separated, as the column line shows. afmshell's own
// force_distance.csv reads back this way (an all-empty column is an absent quantity).
#include <cmath>
#include <map>

#include "io/import_formats.hpp"
#include "io/import_text.hpp"

namespace afm::io::detail {

namespace {

enum class Role { Segment, Time, Piezo, Measured, Deflection, Force, Tip, None };

Role role_of(const std::string& n) {
  static const std::map<std::string, Role> roles{
      {"segment", Role::Segment},       {"time", Role::Time},           {"t", Role::Time},
      {"series time", Role::Time},      {"height piezo", Role::Piezo},  {"piezo height", Role::Piezo},
      {"height", Role::Piezo},          {"piezo", Role::Piezo},         {"z", Role::Piezo},
      {"z piezo", Role::Piezo},         {"distance", Role::Piezo},      {"extension", Role::Piezo},
      {"displacement", Role::Piezo},    {"z position", Role::Piezo},    {"height measured", Role::Measured},
      {"measured height", Role::Measured}, {"z sense", Role::Measured}, {"z sensor", Role::Measured},
      {"deflection", Role::Deflection}, {"vdeflection", Role::Deflection}, {"defl", Role::Deflection},
      {"cantilever deflection", Role::Deflection}, {"force", Role::Force}, {"load", Role::Force},
      {"tip position", Role::Tip}};
  const auto it = roles.find(n);
  return it == roles.end() ? Role::None : it->second;
}

char separator_of(std::string_view header) {
  if (header.find('\t') != std::string_view::npos) return '\t';
  if (header.find(';') != std::string_view::npos) return ';';
  return ',';
}

std::optional<double> comment_number(const nlohmann::json& h, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (h.contains(k) && h[k].is_number()) return h[k].get<double>();
  return std::nullopt;
}

int segment_value(std::string_view cell) {
  const std::string s = lower(trim(cell));
  if (s == "false" || s == "approach" || s == "extend") return 0;
  if (s == "true" || s == "retract") return 1;
  if (s == "pause") return 2;
  if (auto v = try_number(s); v && *v >= 0 && *v <= 1e6 && *v == std::floor(*v)) return static_cast<int>(*v);
  return -1;
}

} // namespace

ForceCurve read_plain(const std::filesystem::path& path, const ImportOptions& o) {
  const TextFile t = read_text_file(path);
  ForceCurve c;
  std::size_t header = 0;
  for (std::size_t i = 0; i < t.lines.size() && header == 0; ++i) {
    const std::string_view l = trim(t.lines[i]);
    if (l.empty()) continue;
    if (l.front() != '#') {
      header = i + 1;
      break;
    }
    const std::string_view body = trim(l.substr(1));
    const auto sep = body.find_first_of(":=");
    if (sep == std::string_view::npos) continue;
    const std::string key(trim(body.substr(0, sep)));
    const std::string_view val = trim(body.substr(sep + 1));
    c.header[key] = try_number(val) ? nlohmann::json(*try_number(val)) : nlohmann::json(std::string(val));
  }
  if (header == 0) fail(t.path, 0, 0, "no column-name line");
  const std::string_view hl = trim(t.lines[header - 1]);
  const char sep = separator_of(hl);
  const auto names = split(hl, sep);
  struct Col {
    Role role;
    UnitSuffix unit;
    std::vector<double>* target = nullptr;
  };
  std::vector<Col> cols;
  std::map<Role, std::vector<double>*> targets{
      {Role::Time, &c.time}, {Role::Piezo, &c.height_piezo}, {Role::Measured, &c.height_measured},
      {Role::Deflection, &c.deflection}, {Role::Force, &c.force}, {Role::Tip, &c.tip_position}};
  bool volts = false;
  nlohmann::json ignored = nlohmann::json::array();
  for (std::size_t j = 0; j < names.size(); ++j) {
    UnitSuffix u = split_unit(names[j]);
    const Role r = role_of(u.name);
    Col col{r, u, nullptr};
    if (r == Role::None) {
      ignored.push_back(std::string(trim(names[j])));
    } else if (r != Role::Segment) {
      const Quantity want = r == Role::Time ? Quantity::Time : r == Role::Force ? Quantity::Force : Quantity::Length;
      const bool ok = u.quantity == want || (r == Role::Deflection && u.quantity == Quantity::Voltage);
      if (!ok) {
        const std::string allowed = allowed_units(want) + (r == Role::Deflection ? ", V, mV" : "");
        fail(t.path, header, j + 1, "column '" + std::string(trim(names[j])) + "': " +
             (u.unit.empty() ? std::string("no unit") : "unit " + u.unit + " is not " + std::string(quantity_name(want))) +
             "; allowed: a suffix _UNIT, (UNIT) or [UNIT] with " + allowed);
      }
      volts = volts || u.quantity == Quantity::Voltage;
      for (const Col& prev : cols)
        if (prev.role == r) fail(t.path, header, j + 1, "column '" + std::string(trim(names[j])) + "' repeats a quantity of an earlier column");
      col.target = targets[r];
    }
    cols.push_back(col);
  }
  if (!ignored.empty()) c.header["ignored_columns"] = ignored; // replaces a comment key of that name
  std::vector<std::size_t> empty(names.size(), 0), rows;
  std::vector<std::vector<std::string_view>> cells;
  for (std::size_t i = header; i < t.lines.size(); ++i) {
    const std::string_view l = trim(t.lines[i]);
    if (l.empty() || l.front() == '#') continue;
    auto row = split(l, sep);
    if (row.size() != names.size())
      fail(t.path, i + 1, 0, std::to_string(row.size()) + " cells; allowed: " + std::to_string(names.size()) + " (one per column name)");
    for (std::size_t j = 0; j < row.size(); ++j) empty[j] += trim(row[j]).empty();
    rows.push_back(i + 1);
    cells.push_back(std::move(row));
  }
  const auto file_k = comment_number(c.header, {"spring_constant_N_per_m", "spring constant", "springConstant"});
  const auto file_s = comment_number(c.header, {"sensitivity_m_per_V", "sensitivity"});
  double v_to_m = 1.0;
  if (volts) v_to_m = require_sensitivity(t.path, o, file_s, "to convert the deflection from volts");
  for (std::size_t j = 0; j < cols.size(); ++j) {
    if (cols[j].role == Role::None || (empty[j] == rows.size() && !rows.empty())) continue;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const std::string_view cell = cells[r][j];
      if (cols[j].role == Role::Segment) {
        const int s = segment_value(cell);
        if (s < 0) fail(t.path, rows[r], j + 1, "segment '" + std::string(trim(cell)) + "'; allowed: 0, 1, 2, ..., False, True, approach, extend, retract, pause");
        c.segment.push_back(s);
      } else {
        const double scale = cols[j].unit.quantity == Quantity::Voltage ? cols[j].unit.si * v_to_m : cols[j].unit.si;
        cols[j].target->push_back(scale * parse_number(cell, t.path, rows[r], j + 1));
      }
    }
  }
  if (volts) {
    c.spring_constant = o.spring_constant ? o.spring_constant : file_k;
    c.sensitivity = v_to_m;
  } else {
    recalibrate(c, t.path, file_k, file_s, o);
  }
  assign_segments(c);
  return c;
}

} // namespace afm::io::detail
