// JPK "TEXT EXPORT" .txt: "# key: value" header lines, then per segment "# segmentIndex:",
// "# segment: extend", "# columns: height vDeflection ...", "# units: m N ...", and
// space-separated rows.
#include <map>

#include "io/import_formats.hpp"
#include "io/import_text.hpp"

namespace afm::io::detail {

namespace {

struct Block {
  std::string name;
  std::vector<std::string> columns, units;
  std::size_t columns_line = 0, units_line = 0;
  nlohmann::json keys = nlohmann::json::object();
  std::vector<std::pair<std::size_t, std::vector<std::string_view>>> rows;
};

nlohmann::json value_of(std::string_view v) {
  if (auto x = try_number(v)) return *x;
  return std::string(v);
}

std::optional<double> number_key(const nlohmann::json& a, const nlohmann::json& b, const char* key) {
  for (const auto* j : {&a, &b})
    if (j->contains(key) && (*j)[key].is_number()) return (*j)[key].get<double>();
  return std::nullopt;
}

int find_col(const Block& b, std::initializer_list<const char*> names) {
  for (const char* n : names)
    for (std::size_t j = 0; j < b.columns.size(); ++j)
      if (b.columns[j] == n) return static_cast<int>(j);
  return -1;
}

} // namespace

ForceCurve read_jpk_txt(const std::filesystem::path& path, const ImportOptions& o) {
  const TextFile t = read_text_file(path);
  ForceCurve c;
  std::vector<Block> blocks;
  for (std::size_t i = 0; i < t.lines.size(); ++i) {
    const std::string_view l = trim(t.lines[i]);
    if (l.empty()) continue;
    if (l.front() == '#') {
      const std::string_view body = trim(l.substr(1));
      const auto colon = body.find(':');
      if (colon == std::string_view::npos) continue;
      const std::string key(trim(body.substr(0, colon)));
      const std::string_view val = trim(body.substr(colon + 1));
      if (key == "segmentIndex" || (key == "segment" && (blocks.empty() || !blocks.back().name.empty())))
        blocks.emplace_back();
      if (blocks.empty()) {
        c.header[key] = value_of(val);
        continue;
      }
      Block& b = blocks.back();
      b.keys[key] = value_of(val);
      if (key == "segment") b.name = std::string(val);
      else if (key == "columns") {
        for (auto s : split_ws(val)) b.columns.emplace_back(s);
        b.columns_line = i + 1;
      } else if (key == "units") {
        for (auto s : split_ws(val)) b.units.emplace_back(s);
        b.units_line = i + 1;
      }
      continue;
    }
    if (blocks.empty() || blocks.back().columns.empty())
      fail(t.path, i + 1, 0, "data before a '# columns:' line");
    blocks.back().rows.emplace_back(i + 1, split_ws(l));
  }
  if (blocks.empty()) fail(t.path, 0, 0, "no segment ('# segment: extend' with '# columns:') in the file");
  std::vector<std::string> seg_names;
  std::optional<double> file_k, file_s;
  bool volts = false, deflection_m = false;
  nlohmann::json segment_keys = nlohmann::json::object();
  for (std::size_t s = 0; s < blocks.size(); ++s) {
    const Block& b = blocks[s];
    if (b.columns.empty()) fail(t.path, 0, 0, "segment " + std::to_string(s) + " has no '# columns:' line");
    if (b.units.size() != b.columns.size())
      fail(t.path, b.units_line ? b.units_line : b.columns_line, 0,
           "'# units:' names " + std::to_string(b.units.size()) + " units for " + std::to_string(b.columns.size()) + " columns");
    const int jd = find_col(b, {"vDeflection"});
    const int jh = find_col(b, {"height"});
    const int jm = find_col(b, {"strainGaugeHeight", "capacitiveSensorHeight", "measuredHeight", "smoothedMeasuredHeight"});
    const int jt = find_col(b, {"seriesTime"});
    if (jd < 0) fail(t.path, b.columns_line, 0, "missing column 'vDeflection' in '# columns:'");
    if (jh < 0 && jm < 0) fail(t.path, b.columns_line, 0, "missing column: no 'height', 'measuredHeight', 'strainGaugeHeight' or 'capacitiveSensorHeight'");
    const std::string du = b.units[jd];
    if (du != "N" && du != "m" && du != "V") fail(t.path, b.units_line, jd + 1, "vDeflection in '" + du + "'; allowed: N, m, V");
    for (int j : {jh, jm, jt})
      if (j >= 0 && b.units[j] != (j == jt ? "s" : "m"))
        fail(t.path, b.units_line, j + 1, b.columns[j] + " in '" + b.units[j] + "'; allowed: " + (j == jt ? "s" : "m"));
    volts = volts || du == "V";
    deflection_m = deflection_m || du == "m";
    if (!file_k) file_k = number_key(b.keys, c.header, "springConstant");
    if (!file_s) file_s = number_key(b.keys, c.header, "sensitivity");
    seg_names.push_back(b.name.empty() ? "segment " + std::to_string(s) : b.name);
    segment_keys[std::to_string(s)] = b.keys;
  }
  c.header["segments"] = segment_keys; // replaces a header key of that name
  double v_to_m = 1.0;
  if (volts) {
    v_to_m = require_sensitivity(t.path, o, file_s, "to convert vDeflection from volts");
    require_spring_constant(t.path, o, file_k, "to convert vDeflection from volts to force");
  }
  for (std::size_t s = 0; s < blocks.size(); ++s) {
    const Block& b = blocks[s];
    const int jd = find_col(b, {"vDeflection"});
    const int jh = find_col(b, {"height"});
    const int jm = find_col(b, {"strainGaugeHeight", "capacitiveSensorHeight", "measuredHeight", "smoothedMeasuredHeight"});
    const int jt = find_col(b, {"seriesTime"});
    for (const auto& [line, cells] : b.rows) {
      if (cells.size() != b.columns.size())
        fail(t.path, line, 0, std::to_string(cells.size()) + " cells; allowed: " + std::to_string(b.columns.size()) + " (one per '# columns:' name)");
      const double d = parse_number(cells[jd], t.path, line, jd + 1);
      if (b.units[jd] == "N") c.force.push_back(d);
      else c.deflection.push_back(b.units[jd] == "V" ? d * v_to_m : d);
      if (jh >= 0) c.height_piezo.push_back(parse_number(cells[jh], t.path, line, jh + 1));
      if (jm >= 0) c.height_measured.push_back(parse_number(cells[jm], t.path, line, jm + 1));
      if (jt >= 0) c.time.push_back(parse_number(cells[jt], t.path, line, jt + 1));
      c.segment.push_back(static_cast<int>(s));
    }
  }
  if (!c.force.empty() && !c.deflection.empty())
    fail(t.path, 0, 0, "vDeflection in N in some segments and in m or V in others");
  if (volts) {
    c.spring_constant = o.spring_constant ? o.spring_constant : file_k;
    c.sensitivity = v_to_m;
  } else {
    recalibrate(c, t.path, file_k, file_s, o);
  }
  for (auto* col : {&c.height_piezo, &c.height_measured, &c.time})
    if (col->size() != c.segment.size()) col->clear();
  assign_segments(c, seg_names);
  return c;
}

} // namespace afm::io::detail
