#include "sim/sweep_grid.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "io/units.hpp"
#include "sim/case_keys.hpp"
#include "sim/sweep_groups.hpp"

namespace afm::sim {
namespace {

const char* kSyntax = "expected KEY=START:STOP:N, KEY=START:STOP:N:log or KEY=v1,v2,...";

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto p = s.find(sep, start);
    out.push_back(trim(s.substr(start, p == std::string_view::npos ? std::string_view::npos : p - start)));
    if (p == std::string_view::npos) return out;
    start = p + 1;
  }
}

std::string canonical_key(const std::string& key) {
  for (std::string_view p : {"shell.", "fluid."})
    if (key.starts_with(p)) return key.substr(p.size());
  return key;
}

/// Both-wall keys spelled out per wall; tip_radius is the cantilever's.
std::vector<std::string> key_inputs(const std::string& key) {
  for (const char* w : {"w0", "delta_a", "hamaker"})
    if (key == w) return {std::string("cantilever.") + w, std::string("substrate.") + w};
  if (key == "tip_radius") return {"cantilever.tip_radius"};
  return {key};
}

} // namespace

std::vector<double> parse_at_list(const std::string& text) {
  std::vector<double> out;
  if (text.empty()) return out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.find_first_not_of(" \t") == std::string::npos)
      throw std::invalid_argument("--at " + text + ": an empty value; expected Delta_C values such as 50nm,100nm");
    out.push_back(io::parse_quantity(item, io::Dimension::Length, "--at"));
  }
  return out;
}

SweepAxis parse_axis(std::string_view text) {
  const std::string where = "--vary " + std::string(text);
  const auto eq = text.find('=');
  if (eq == std::string_view::npos) throw std::invalid_argument(where + ": no '='; " + kSyntax);
  SweepAxis a;
  a.key = canonical_key(trim(text.substr(0, eq)));
  a.range = trim(text.substr(eq + 1));
  if (a.key.empty()) throw std::invalid_argument(where + ": no KEY before '='; " + kSyntax);
  if (a.range.empty()) throw std::invalid_argument(where + ": no RANGE after '='; " + kSyntax);
  a.group = is_sweep_group(a.key);
  io::Dimension dim = io::Dimension::Dimensionless;
  if (!a.group) {
    try {
      dim = find_key(a.key).dimension;
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument(where + ": unknown key " + a.key + "; allowed: case keys " + key_list() +
                                  "; dimensionless groups " + sweep_group_list());
    }
  }
  const auto value = [&](const std::string& v) {
    if (v.empty()) throw std::invalid_argument(where + ": an empty value; " + kSyntax);
    return io::parse_quantity(v, dim, where);
  };

  if (a.range.find(',') != std::string::npos || a.range.find(':') == std::string::npos) {
    a.spacing = "list";
    for (const std::string& v : split(a.range, ',')) a.values.push_back(value(v));
    if (a.values.size() > kMaxAxisValues)
      throw std::invalid_argument(where + ": more than " + std::to_string(kMaxAxisValues) + " values");
    return a;
  }
  const auto f = split(a.range, ':');
  if (f.size() != 3 && f.size() != 4)
    throw std::invalid_argument(where + ": " + std::to_string(f.size()) + " fields separated by ':'; " + kSyntax);
  const double start = value(f[0]), stop = value(f[1]);
  long long n = 0;
  const auto [end, ec] = std::from_chars(f[2].data(), f[2].data() + f[2].size(), n);
  if (ec != std::errc() || end != f[2].data() + f[2].size())
    throw std::invalid_argument(where + ": N = '" + f[2] + "' is not a whole number; " + kSyntax);
  if (n < 1 || n > static_cast<long long>(kMaxAxisValues))
    throw std::invalid_argument(where + ": N = " + f[2] + " must be in 1.." + std::to_string(kMaxAxisValues));
  a.spacing = f.size() == 4 ? f[3] : "linear";
  if (a.spacing == "lin") a.spacing = "linear";
  if (a.spacing != "linear" && a.spacing != "log")
    throw std::invalid_argument(where + ": spacing '" + f[3] + "' is neither log nor lin; " + kSyntax);
  if (a.spacing == "log" && !(start > 0 && stop > 0))
    throw std::invalid_argument(where + ": log spacing needs START and STOP > 0 (a negative key such as hamaker: list the values)");
  for (long long k = 0; k < n; ++k) {
    const double t = n == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(n - 1);
    double v = a.spacing == "log" ? std::exp(std::log(start) + t * (std::log(stop) - std::log(start)))
                                  : start + t * (stop - start);
    if (k == 0) v = start;
    if (k == n - 1 && n > 1) v = stop;
    a.values.push_back(v);
  }
  return a;
}

std::size_t SweepGrid::size() const {
  if (axes.empty()) return 0;
  std::size_t n = 1;
  for (const SweepAxis& a : axes) n *= a.values.size();
  return n;
}

std::vector<double> SweepGrid::values(std::size_t index) const {
  std::vector<double> v(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    const std::size_t n = axes[k].values.size();
    v[k] = axes[k].values[index % n];
    index /= n;
  }
  return v;
}

std::vector<std::string> axis_inputs(const model::Case& base, const SweepAxis& axis) {
  if (!axis.group) return key_inputs(axis.key);
  return group_inputs(base, axis.key);
}

SweepGrid make_grid(std::vector<SweepAxis> axes, const model::Case& base) {
  if (axes.empty()) throw std::invalid_argument("sweep: give at least one --vary KEY=RANGE");
  std::vector<std::pair<std::string, std::string>> written; // input, axis key
  std::size_t n = 1;
  for (const SweepAxis& a : axes) {
    if (a.values.empty()) throw std::invalid_argument("--vary " + a.key + ": no values");
    try {
      model::Case probe = base; // throws, saying why, when the axis does not apply to the case
      if (a.group) set_group(probe, a.key, a.values.front());
      else set_key(probe, a.key, a.values.front());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--vary " + a.key + "=" + a.range + ": " + e.what());
    }
    for (const std::string& in : axis_inputs(base, a)) {
      const auto it = std::find_if(written.begin(), written.end(), [&](const auto& w) { return w.first == in; });
      if (it != written.end())
        throw std::invalid_argument("--vary " + it->second + " and --vary " + a.key + " both set " + in +
                                    "; vary each case input once");
      written.emplace_back(in, a.key);
    }
    if (n > kMaxSweepPoints / a.values.size())
      throw std::invalid_argument("sweep: more than " + std::to_string(kMaxSweepPoints) + " points");
    n *= a.values.size();
  }
  return SweepGrid{std::move(axes)};
}

model::Case point_case(const model::Case& base, const SweepGrid& grid, std::size_t index) {
  model::Case c = base;
  const std::vector<double> v = grid.values(index);
  const auto apply = [&](bool groups) {
    for (std::size_t k = 0; k < grid.axes.size(); ++k) {
      const SweepAxis& a = grid.axes[k];
      if (a.group != groups) continue;
      try {
        if (a.group) set_group(c, a.key, v[k]);
        else set_key(c, a.key, v[k]);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("sweep point " + std::to_string(index) + ": " + e.what());
      }
    }
  };
  apply(false);
  apply(true);
  return c;
}

} // namespace afm::sim
