// Format detection, dispatch, and what every format shares: derived columns and checks.
#include <algorithm>
#include <cmath>
#include <fstream>

#include "io/force_curve.hpp"
#include "io/import_formats.hpp"
#include "io/import_text.hpp"

namespace afm::io {
namespace detail {

namespace {

std::string first_bytes(const std::filesystem::path& path, std::size_t n) {
  std::ifstream f(path, std::ios::binary);
  std::string s(n, '\0');
  f.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(f.gcount()));
  return s;
}

bool looks_like_ntmdt(const std::string& head) {
  const auto nl = head.find_first_of("\r\n");
  const std::string first = head.substr(0, nl);
  const auto cells = split(first, '\t');
  if (cells.size() < 2) return false;
  bool comma = false;
  for (auto c : cells) {
    if (!try_number(c, ',')) return false;
    comma = comma || c.find(',') != std::string_view::npos;
  }
  return comma || cells.size() == 3;
}

} // namespace

std::string detect_format(const std::filesystem::path& path) {
  const std::string head = first_bytes(path, 4096);
  const std::string ext = lower(path.extension().string());
  if (head.rfind("PK\x03\x04", 0) == 0 || ext == ".jpk-force") return "jpk-force";
  if (head.find("# BEGIN METADATA") != std::string::npos || ext == ".tab") return "tab";
  if (head.find("Force-Distance Curve") != std::string::npos) return "workshop";
  if (head.rfind("# TEXT EXPORT", 0) == 0 || head.find("\n# segment:") != std::string::npos) return "jpk-txt";
  if (looks_like_ntmdt(head)) return "ntmdt";
  if (ext == ".csv" || ext == ".tsv" || ext == ".txt" || ext == ".dat") return "plain";
  return "";
}

double require_spring_constant(const std::string& path, const ImportOptions& o,
                               std::optional<double> from_file, const std::string& why) {
  if (o.spring_constant) return *o.spring_constant;
  if (from_file) return *from_file;
  fail(path, 0, 0, "no spring constant in the file, and it is needed " + why +
                       "; give it with --spring-constant N/m");
}

double require_sensitivity(const std::string& path, const ImportOptions& o,
                           std::optional<double> from_file, const std::string& why) {
  if (o.sensitivity) return *o.sensitivity;
  if (from_file) return *from_file;
  fail(path, 0, 0, "no sensitivity (InvOLS) in the file, and it is needed " + why +
                       "; give it with --sensitivity m/V");
}

void recalibrate(ForceCurve& c, const std::string&, std::optional<double> file_k,
                 std::optional<double> file_s, const ImportOptions& o) {
  double fscale = 1.0, dscale = 1.0;
  if (o.sensitivity && file_s) {
    dscale = *o.sensitivity / *file_s;
    fscale *= dscale;
  }
  if (o.spring_constant && file_k) fscale *= *o.spring_constant / *file_k;
  for (double& v : c.force) v *= fscale;
  for (double& v : c.deflection) v *= dscale;
  c.spring_constant = o.spring_constant ? o.spring_constant : file_k;
  c.sensitivity = o.sensitivity ? o.sensitivity : file_s;
}

} // namespace detail

const std::vector<std::string>& import_formats() {
  static const std::vector<std::string> f{"tab", "jpk-force", "jpk-txt", "workshop", "ntmdt", "plain"};
  return f;
}

namespace {

constexpr std::size_t kMinPoints = 10;

void finish(ForceCurve& c, const std::string& path) {
  using detail::fail;
  const std::size_t n = c.points();
  if (n < kMinPoints)
    fail(path, 0, 0, "too few points: " + std::to_string(n) + "; at least " + std::to_string(kMinPoints) + " needed");
  if (c.force.empty() && c.deflection.empty())
    fail(path, 0, 0, "missing column: neither force nor deflection; allowed: a force (N) or deflection (m or V) column");
  if (c.travel_height().empty() && c.tip_position.empty())
    fail(path, 0, 0, "missing column: no height (piezo or measured) and no tip position");
  if (c.force.empty())
    c.spring_constant = detail::require_spring_constant(path, {}, c.spring_constant, "to compute the force from the deflection");
  if (c.spring_constant && !(*c.spring_constant > 0))
    fail(path, 0, 0, "spring constant " + std::to_string(*c.spring_constant) + " N/m; allowed: > 0");
  if (c.force.empty())
    for (double d : c.deflection) c.force.push_back(*c.spring_constant * d);
  if (c.deflection.empty() && c.spring_constant)
    for (double f : c.force) c.deflection.push_back(f / *c.spring_constant);
  const auto& h = c.height_measured.empty() ? c.height_piezo : c.height_measured;
  if (c.tip_position.empty() && !h.empty() && !c.deflection.empty())
    for (std::size_t i = 0; i < n; ++i) c.tip_position.push_back(h[i] + c.deflection[i]);
  for (const auto* col : {&c.time, &c.height_piezo, &c.height_measured, &c.deflection, &c.force, &c.tip_position}) {
    if (!col->empty() && col->size() != n)
      fail(path, 0, 0, "columns of different lengths (" + std::to_string(col->size()) + " and " + std::to_string(n) + " rows)");
    for (double v : *col)
      if (!std::isfinite(v)) fail(path, 0, 0, "a non-finite value after calibration");
  }
  if (c.segments.empty() || c.segments[0].points == 0)
    fail(path, 0, 0, "no approach (extend) segment");
  c.source = path;
}

} // namespace

ForceCurve read_force_file(const std::filesystem::path& path, const ImportOptions& options) {
  const std::string p = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) detail::fail(p, 0, 0, "no such file");
  std::string format = options.format;
  if (format.empty()) {
    format = detail::detect_format(path);
    if (format.empty())
      detail::fail(p, 0, 0, "cannot tell the format; give it with --format (allowed: tab, jpk-force, jpk-txt, workshop, ntmdt, plain)");
  }
  ForceCurve c;
  if (format == "tab") c = detail::read_tab(path, options);
  else if (format == "jpk-force") c = detail::read_jpk_force(path, options);
  else if (format == "jpk-txt") c = detail::read_jpk_txt(path, options);
  else if (format == "workshop") c = detail::read_workshop(path, options);
  else if (format == "ntmdt") c = detail::read_ntmdt(path, options);
  else if (format == "plain") c = detail::read_plain(path, options);
  else detail::fail(p, 0, 0, "--format " + format + ": allowed: tab, jpk-force, jpk-txt, workshop, ntmdt, plain");
  c.format = format;
  finish(c, p);
  return c;
}

} // namespace afm::io
