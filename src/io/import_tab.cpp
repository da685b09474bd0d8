// afmformats .tab: "# afmformats VER", "# BEGIN METADATA", "# " + JSON lines, "# END METADATA",
// then the last "#" line before the data names the tab-separated SI columns.
#include <cmath>
#include <map>

#include "io/import_formats.hpp"
#include "io/import_text.hpp"

namespace afm::io::detail {

namespace {

std::string strip_hash(std::string_view line) {
  line.remove_prefix(1);
  if (!line.empty() && line.front() == ' ') line.remove_prefix(1);
  return std::string(line);
}

std::optional<double> meta_number(const nlohmann::json& meta, const char* key) {
  if (meta.contains(key) && meta[key].is_number()) return meta[key].get<double>();
  return std::nullopt;
}

} // namespace

ForceCurve read_tab(const std::filesystem::path& path, const ImportOptions& o) {
  const TextFile t = read_text_file(path);
  ForceCurve c;
  std::string json_text;
  std::size_t json_line = 0, header_line = 0, first_data = 0;
  bool in_meta = false, ended = false;
  for (std::size_t i = 0; i < t.lines.size(); ++i) {
    const std::string_view l = trim(t.lines[i]);
    if (l.empty()) continue;
    if (l.front() != '#') {
      first_data = i + 1;
      break;
    }
    if (l.starts_with("# BEGIN METADATA")) in_meta = true, json_line = i + 2;
    else if (l.starts_with("# END METADATA")) in_meta = false, ended = true;
    else if (in_meta) json_text += strip_hash(l) + "\n";
    header_line = i + 1;
  }
  if (in_meta && !ended) fail(t.path, json_line - 1, 0, "# BEGIN METADATA without # END METADATA");
  if (first_data == 0) fail(t.path, 0, 0, "no data rows after the header");
  if (header_line == 0) fail(t.path, first_data, 0, "no '# column names' line before the data");
  if (!json_text.empty()) {
    try {
      c.header = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::exception& e) { // parse_error, and out_of_range for numbers past double
      fail(t.path, json_line, 0, std::string("metadata is not valid JSON (") + e.what() + ")");
    }
    if (!c.header.is_object()) fail(t.path, json_line, 0, "metadata is not a JSON object");
  }
  const std::string header_text = strip_hash(trim(t.lines[header_line - 1]));
  const auto names = split(header_text, '\t');
  std::map<std::string, std::vector<double>*> known{
      {"force", &c.force},         {"height (measured)", &c.height_measured},
      {"height (piezo)", &c.height_piezo}, {"time", &c.time}, {"tip position", &c.tip_position}};
  std::vector<std::vector<double>*> target(names.size(), nullptr);
  int segment_col = -1;
  for (std::size_t j = 0; j < names.size(); ++j) {
    const std::string n(trim(names[j]));
    if (n == "segment") segment_col = static_cast<int>(j);
    else if (auto it = known.find(n); it != known.end()) target[j] = it->second;
  }
  bool has_force = false;
  for (std::size_t j = 0; j < names.size(); ++j) has_force = has_force || target[j] == &c.force;
  if (!has_force)
    fail(t.path, header_line, 0, "missing column 'force'; the column line names: force, height (measured), height (piezo), segment, time, tip position");
  for (std::size_t i = first_data - 1; i < t.lines.size(); ++i) {
    const std::string_view l = trim(t.lines[i]);
    if (l.empty() || l.front() == '#') continue;
    const auto cells = split(l, '\t');
    if (cells.size() != names.size())
      fail(t.path, i + 1, 0, std::to_string(cells.size()) + " cells; allowed: " + std::to_string(names.size()) + " (one per column name)");
    for (std::size_t j = 0; j < cells.size(); ++j) {
      if (static_cast<int>(j) == segment_col) {
        const std::string s = lower(trim(cells[j]));
        if (s == "false" || s == "0") c.segment.push_back(0);
        else if (s == "true" || s == "1") c.segment.push_back(1);
        else if (auto v = try_number(s); v && *v >= 0 && *v <= 1e6 && *v == std::floor(*v)) c.segment.push_back(static_cast<int>(*v));
        else fail(t.path, i + 1, j + 1, "segment '" + std::string(cells[j]) + "'; allowed: False, True, 0, 1, 2, ...");
      } else if (target[j]) {
        target[j]->push_back(parse_number(cells[j], t.path, i + 1, j + 1));
      }
    }
  }
  const auto k = meta_number(c.header, "spring constant");
  const auto s = meta_number(c.header, "sensitivity");
  recalibrate(c, t.path, k, s, o);
  assign_segments(c);
  return c;
}

} // namespace afm::io::detail
