#include "io/import_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace afm::io::detail {

TextFile read_text_file(const std::filesystem::path& path) {
  TextFile t{path.string(), {}};
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(t.path, 0, 0, "cannot open the file");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  if (s.find('\0') != std::string::npos)
    fail(t.path, 0, 0, "binary content (a NUL byte) in a text format");
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == '\n' || s[i] == '\r') {
      if (i == s.size() && start == i) break;
      t.lines.emplace_back(s.substr(start, i - start));
      if (i < s.size() && s[i] == '\r' && i + 1 < s.size() && s[i + 1] == '\n') ++i;
      start = i + 1;
    }
  }
  return t;
}

void fail(const std::string& path, std::size_t line, std::size_t column, const std::string& what) {
  std::string m = path + ": ";
  if (line > 0) m += "line " + std::to_string(line) + ", ";
  if (column > 0) m += "column " + std::to_string(column) + ", ";
  throw ImportError(m + what);
}

std::string_view trim(std::string_view s) {
  auto sp = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && sp(s.front())) s.remove_prefix(1);
  while (!s.empty() && sp(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i)
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  return out;
}

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

bool starts_with_ci(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && lower(s.substr(0, prefix.size())) == lower(prefix);
}

std::optional<double> try_number(std::string_view cell, char decimal) {
  cell = trim(cell);
  std::string buf(cell);
  if (decimal != '.') std::replace(buf.begin(), buf.end(), decimal, '.');
  if (!buf.empty() && buf.front() == '+') buf.erase(0, 1);
  double v = 0;
  const auto r = std::from_chars(buf.data(), buf.data() + buf.size(), v);
  if (buf.empty() || r.ec != std::errc() || r.ptr != buf.data() + buf.size()) return std::nullopt;
  return v;
}

double parse_number(std::string_view cell, const std::string& path, std::size_t line,
                    std::size_t column, char decimal) {
  const std::string_view c = trim(cell);
  if (c.empty()) fail(path, line, column, "empty cell; allowed: a number");
  const auto v = try_number(c, decimal);
  const std::string example = decimal == ',' ? "-1234,5678" : "1.5e-9";
  if (!v) fail(path, line, column, "non-numeric cell '" + std::string(c) + "'; allowed: a number such as " + example);
  if (std::isnan(*v)) fail(path, line, column, "NaN cell '" + std::string(c) + "'; allowed: finite numbers only");
  if (!std::isfinite(*v)) fail(path, line, column, "infinite cell '" + std::string(c) + "'; allowed: finite numbers only");
  return *v;
}

namespace {

struct UnitDef {
  std::string_view symbol;
  Quantity quantity;
  double si;
};

constexpr UnitDef kSuffixUnits[] = {
    {"m", Quantity::Length, 1.0},     {"mm", Quantity::Length, 1e-3}, {"um", Quantity::Length, 1e-6},
    {"µm", Quantity::Length, 1e-6},   {"μm", Quantity::Length, 1e-6}, {"nm", Quantity::Length, 1e-9},
    {"pm", Quantity::Length, 1e-12},  {"N", Quantity::Force, 1.0},    {"mN", Quantity::Force, 1e-3},
    {"uN", Quantity::Force, 1e-6},    {"µN", Quantity::Force, 1e-6},  {"nN", Quantity::Force, 1e-9},
    {"pN", Quantity::Force, 1e-12},   {"s", Quantity::Time, 1.0},     {"ms", Quantity::Time, 1e-3},
    {"us", Quantity::Time, 1e-6},     {"V", Quantity::Voltage, 1.0},  {"mV", Quantity::Voltage, 1e-3},
};

const UnitDef* find_suffix_unit(std::string_view sym) {
  for (const auto& u : kSuffixUnits)
    if (u.symbol == sym) return &u;
  return nullptr;
}

std::string normalise_name(std::string_view s) {
  std::string out;
  bool sep = false;
  for (char c : trim(s)) {
    if (c == '_' || c == ' ' || c == '-' || c == '(' || c == ')' || c == '[' || c == ']' || c == '.') {
      sep = true;
      continue;
    }
    if (sep && !out.empty()) out += ' ';
    sep = false;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

} // namespace

UnitSuffix split_unit(std::string_view header) {
  const std::string_view h = trim(header);
  auto make = [&](std::string_view name, std::string_view sym) {
    if (const UnitDef* u = find_suffix_unit(trim(sym))) return UnitSuffix{normalise_name(name), std::string(trim(sym)), u->quantity, u->si};
    return UnitSuffix{normalise_name(h), "", Quantity::None, 1.0};
  };
  if (!h.empty() && (h.back() == ')' || h.back() == ']')) {
    const char open = h.back() == ')' ? '(' : '[';
    const auto p = h.rfind(open);
    if (p != std::string_view::npos) return make(h.substr(0, p), h.substr(p + 1, h.size() - p - 2));
  }
  const auto p = h.rfind('_');
  if (p != std::string_view::npos) return make(h.substr(0, p), h.substr(p + 1));
  return UnitSuffix{normalise_name(h), "", Quantity::None, 1.0};
}

std::string_view quantity_name(Quantity q) {
  switch (q) {
  case Quantity::Length: return "a length";
  case Quantity::Force: return "a force";
  case Quantity::Time: return "a time";
  case Quantity::Voltage: return "a voltage";
  case Quantity::None: return "no unit";
  }
  return "";
}

std::string allowed_units(Quantity q) {
  switch (q) {
  case Quantity::Length: return "m, mm, um, nm, pm";
  case Quantity::Force: return "N, mN, uN, nN, pN";
  case Quantity::Time: return "s, ms, us";
  case Quantity::Voltage: return "V, mV";
  case Quantity::None: return "";
  }
  return "";
}

void assign_segments(ForceCurve& curve, const std::vector<std::string>& names) {
  const std::size_t n = std::max({curve.force.size(), curve.deflection.size(), curve.travel_height().size()});
  if (curve.segment.empty()) {
    curve.segment.assign(n, 0);
    const auto& h = curve.travel_height();
    if (h.size() == n && n > 2) {
      std::size_t turn = 0;
      for (std::size_t i = 1; i < n; ++i)
        if (std::abs(h[i] - h[0]) > std::abs(h[turn] - h[0])) turn = i;
      if (n - turn > 2)
        for (std::size_t i = turn + 1; i < n; ++i) curve.segment[i] = 1;
    }
  }
  std::vector<std::string> named = names;
  if (!names.empty()) {
    // File segments by their role: the first extend/approach is 0, the first retract 1,
    // the others (pauses) 2, 3, ... in file order.
    std::vector<int> role(names.size(), -1);
    auto first = [&](std::initializer_list<const char*> keys, int r) {
      for (std::size_t i = 0; i < names.size(); ++i)
        for (const char* k : keys)
          if (role[i] < 0 && lower(names[i]) == k) return void(role[i] = r);
    };
    first({"extend", "approach"}, 0);
    first({"retract"}, 1);
    int next = 2;
    for (int& r : role)
      if (r < 0) r = next++;
    named.assign(static_cast<std::size_t>(next), "");
    for (std::size_t i = 0; i < names.size(); ++i) named[role[i]] = names[i];
    for (int& s : curve.segment)
      if (s >= 0 && static_cast<std::size_t>(s) < role.size()) s = role[s];
  }
  curve.segments.clear();
  int max_seg = -1;
  for (int s : curve.segment) max_seg = std::max(max_seg, s);
  for (int s = 0; s <= max_seg; ++s) {
    SegmentInfo info{s, "", 0};
    info.points = static_cast<std::size_t>(std::count(curve.segment.begin(), curve.segment.end(), s));
    if (static_cast<std::size_t>(s) < named.size() && !named[s].empty()) info.name = named[s];
    else info.name = s == 0 ? "approach" : s == 1 ? "retract" : "pause";
    curve.segments.push_back(info);
  }
}

} // namespace afm::io::detail
