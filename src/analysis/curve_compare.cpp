// Comparison of two force-deformation curves; see curve_compare.hpp.
#include "analysis/curve_compare.hpp"
#include "path/acceptance.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace afm::analysis {

const std::array<std::string, 5>& energy_names() {
  static const std::array<std::string, 5> n = {"W_stretch", "W_bend", "W_int", "W_gas", "W_surface"};
  return n;
}

namespace {

void push_observables(SampledCurve& s, const model::Model& m, double d, const path::Observables& o) {
  const auto& sc = m.scales;
  s.delta_c.push_back(d);
  s.force.push_back(o.force * sc.force());
  s.gas_pressure.push_back((m.fluid.PA + o.overpressure) * sc.pressure());
  const double w[5] = {o.W_stretch, o.W_bend, o.W_int, o.W_gas, o.W_surface};
  for (int k = 0; k < 5; ++k) s.energies[k].push_back(w[k] * sc.energy());
}

/// Linear interpolation of the observables along the traced curve at Delta_C^ = d.
std::optional<path::Observables> interpolate(const path::ForceCurve& c, double d) {
  const auto& p = c.points;
  for (size_t i = 1; i < p.size(); ++i) {
    const double a = p[i - 1].delta_c, b = p[i].delta_c;
    if ((a - d) * (b - d) <= 0 && a != b) {
      const double t = (d - a) / (b - a);
      auto mix = [t](double x, double y) { return x + t * (y - x); };
      path::Observables o = p[i - 1].obs;
      const auto& q = p[i].obs;
      o.force = mix(o.force, q.force);
      o.overpressure = mix(o.overpressure, q.overpressure);
      o.W_stretch = mix(o.W_stretch, q.W_stretch);
      o.W_bend = mix(o.W_bend, q.W_bend);
      o.W_int = mix(o.W_int, q.W_int);
      o.W_gas = mix(o.W_gas, q.W_gas);
      o.W_surface = mix(o.W_surface, q.W_surface);
      return o;
    }
  }
  if (!p.empty() && std::abs(p.back().delta_c - d) < 1e-12) return p.back().obs;
  return std::nullopt;
}

std::string lower_trim(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  auto issp = [](unsigned char ch) { return std::isspace(ch) || ch == '"' || ch == '\''; };
  while (!s.empty() && issp(s.back())) s.pop_back();
  size_t i = 0;
  while (i < s.size() && issp(s[i])) ++i;
  return s.substr(i);
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == sep) { out.push_back(cur); cur.clear(); }
    else if (ch != '\r') cur += ch;
  }
  out.push_back(cur);
  return out;
}

/// Splits a header cell into quantity name and unit: "Force (nN)", "force [uN]", "delta_c_m",
/// "force N". The name has '_' and runs of blanks turned into single blanks.
void name_and_unit(const std::string& cell, std::string& name, std::string& unit) {
  std::string s = lower_trim(cell);
  name = s;
  unit.clear();
  const size_t open = s.find_first_of("[(");
  if (open != std::string::npos) {
    const size_t close = s.find_first_of("])", open);
    name = s.substr(0, open);
    unit = lower_trim(s.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1));
  } else {
    const size_t cut = s.find_last_of("_ ");
    if (cut != std::string::npos) {
      name = s.substr(0, cut);
      unit = s.substr(cut + 1);
    }
  }
  std::string n;
  for (char ch : name) {
    const char c2 = (ch == '_' || ch == '-' || std::isspace(static_cast<unsigned char>(ch))) ? ' ' : ch;
    if (c2 == ' ' && (n.empty() || n.back() == ' ')) continue;
    n += c2;
  }
  while (!n.empty() && n.back() == ' ') n.pop_back();
  name = n;
  // micro sign (UTF-8 U+00B5 and Greek mu U+03BC) -> u
  for (const std::string mu : {"\xc2\xb5", "\xce\xbc"}) {
    const size_t p = unit.find(mu);
    if (p != std::string::npos) unit.replace(p, mu.size(), "u");
  }
}

std::optional<double> length_factor(const std::string& u) {
  if (u == "m") return 1.0;
  if (u == "mm") return 1e-3;
  if (u == "um") return 1e-6;
  if (u == "nm") return 1e-9;
  return std::nullopt;
}
std::optional<double> force_factor(const std::string& u) {
  if (u == "n") return 1.0;
  if (u == "mn") return 1e-3;
  if (u == "un") return 1e-6;
  if (u == "nn") return 1e-9;
  if (u == "pn") return 1e-12;
  return std::nullopt;
}

const char* kAllowed =
    "allowed: a deformation column named delta_c, deformation, displacement, indentation or compression "
    "and a force column named force or load, each with its unit as a suffix (delta_c_m, force_N) or in "
    "brackets (Deformation (nm), force [uN]); lengths m, mm, um, nm; forces N, mN, uN, nN, pN";

bool is_deformation_name(const std::string& n) {
  for (const char* k : {"delta c", "deltac", "delta", "deformation", "displacement", "indentation", "compression"})
    if (n == k) return true;
  return false;
}
bool is_force_name(const std::string& n) { return n == "force" || n == "load" || n == "f"; }

/// `text` with control bytes as \xNN: messages never echo a binary header raw.
std::string printable(const std::string& text) {
  std::string out;
  for (unsigned char ch : text) {
    if (ch >= 0x20 && ch != 0x7f) out += static_cast<char>(ch);
    else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", ch);
      out += hex;
    }
  }
  return out;
}

} // namespace

namespace {
/// First bracket [i-1, i] of the traced points that contains d (Delta_C^), or 0 if none.
size_t first_bracket(const path::ForceCurve& c, double d) {
  const auto& p = c.points;
  for (size_t i = 1; i < p.size(); ++i)
    if ((p[i - 1].delta_c - d) * (p[i].delta_c - d) <= 0 && p[i - 1].delta_c != p[i].delta_c) return i;
  return 0;
}

/// Estimated error of linear interpolation of F at d within bracket [i-1, i]: max |F''| over
/// the second divided differences of the neighbouring triples, times (d - a)(b - d) / 2.
double interpolation_error(const path::ForceCurve& c, size_t i, double d) {
  const auto& p = c.points;
  auto dd2 = [&](size_t k) { // triple k-1, k, k+1
    const double x0 = p[k - 1].delta_c, x1 = p[k].delta_c, x2 = p[k + 1].delta_c;
    if (x0 == x1 || x1 == x2 || x0 == x2) return 0.0;
    const double s01 = (p[k].obs.force - p[k - 1].obs.force) / (x1 - x0);
    const double s12 = (p[k + 1].obs.force - p[k].obs.force) / (x2 - x1);
    return std::abs(2.0 * (s12 - s01) / (x2 - x0));
  };
  double f2 = 0.0;
  if (i >= 2) f2 = std::max(f2, dd2(i - 1));
  if (i + 1 < p.size()) f2 = std::max(f2, dd2(i));
  const double a = p[i - 1].delta_c, b = p[i].delta_c;
  return 0.5 * f2 * std::abs((d - a) * (b - d));
}
} // namespace

ExactSolve solve_at_delta_c(path::EquilibriumSolver& solver, const path::ForceCurve& curve, double d,
                            const model::Model* m) {
  ExactSolve r;
  const auto& p = curve.points;
  if (p.empty()) {
    r.how = "no traced point";
    return r;
  }
  const path::Control target{path::ControlKind::CantileverPosition, curve.z_cs_zero - d};
  // starting points: the bracket's ends, the nearer first (beyond the curve: its nearest end)
  std::vector<size_t> starts;
  if (const size_t i = first_bracket(curve, d); i > 0) {
    const bool lower_nearer = std::abs(p[i - 1].delta_c - d) <= std::abs(p[i].delta_c - d);
    starts = lower_nearer ? std::vector<size_t>{i - 1, i} : std::vector<size_t>{i, i - 1};
  } else {
    size_t best = 0;
    for (size_t k = 0; k < p.size(); ++k)
      if (std::abs(p[k].delta_c - d) < std::abs(p[best].delta_c - d)) best = k;
    starts = {best};
  }
  std::string why;
  // A converged u is the answer where its state is acceptable; else `why` says so.
  auto done = [&](Eigen::VectorXd& u, const std::string& how) {
    const path::Observables o = solver.observe(u);
    std::string reject;
    if (m && !path::acceptable(o, *m, reject)) {
      why = "the state " + how + " is not acceptable: " + reject;
      return false;
    }
    r.ok = true;
    r.u = std::move(u);
    r.obs = o;
    r.how = how;
    return true;
  };
  // The state interpolated linearly inside the bracket (the tracer's own secant predictor).
  if (const size_t i = first_bracket(curve, d); i > 0) {
    const double t = (d - p[i - 1].delta_c) / (p[i].delta_c - p[i - 1].delta_c);
    Eigen::VectorXd u = p[i - 1].u + t * (p[i].u - p[i - 1].u);
    ++r.newton_solves;
    const auto sum = solver.solve(target, u);
    if (sum.ok && done(u, "from the state interpolated between points " + std::to_string(i - 1) + " and " +
                              std::to_string(i)))
      return r;
    if (!sum.ok) why = sum.message;
  }
  for (size_t k : starts) {
    Eigen::VectorXd u = p[k].u;
    ++r.newton_solves;
    const auto sum = solver.solve(target, u);
    if (sum.ok && done(u, "from point " + std::to_string(k))) return r;
    if (!sum.ok) why = sum.message;
  }
  // Pole-height control inside the bracket (the tracer's own control, well posed where a fixed
  // z_cs is not: across the force drop of buckling), secant on the pole height until z_cs is
  // the target to 1e-12 R0.
  if (const size_t i = first_bracket(curve, d); i > 0) {
    Eigen::VectorXd ua = p[i - 1].u, ub = p[i].u;
    double ca = solver.control_value(path::ControlKind::PoleHeight, ua), za = p[i - 1].obs.z_cs;
    double cb = solver.control_value(path::ControlKind::PoleHeight, ub), zb = p[i].obs.z_cs;
    for (int it = 0; it < 40 && za != zb; ++it) {
      const double cn = cb + (target.value - zb) * (cb - ca) / (zb - za);
      Eigen::VectorXd u = ub + ((cn - cb) / (cb - ca)) * (ub - ua);
      ++r.newton_solves;
      const auto sum = solver.solve({path::ControlKind::PoleHeight, cn}, u);
      if (!sum.ok) { why = sum.message; break; }
      const double zn = solver.control_value(path::ControlKind::CantileverPosition, u);
      if (std::abs(zn - target.value) <= 1e-12) {
        if (done(u, "by pole-height control between points " + std::to_string(i - 1) + " and " +
                        std::to_string(i) + " (" + std::to_string(it + 1) + " secant steps, z_cs to 1e-12 R0)"))
          return r;
        break;
      }
      ua = std::move(ub); ca = cb; za = zb;
      ub = std::move(u); cb = cn; zb = zn;
    }
  }
  // Substeps in z_cs from the nearer start.
  const size_t k0 = starts.front();
  const double z0 = p[k0].obs.z_cs, z1 = target.value;
  for (int n : {2, 4, 8, 16}) {
    Eigen::VectorXd u = p[k0].u, u_prev = u;
    double z_prev = z0;
    bool ok = true;
    for (int j = 1; j <= n && ok; ++j) {
      const double z = z0 + (z1 - z0) * j / n;
      Eigen::VectorXd guess = u;
      if (j > 1) guess = u + (u - u_prev) * ((z - z_prev) / (z_prev - (z0 + (z1 - z0) * (j - 2) / n)));
      ++r.newton_solves;
      auto sum = solver.solve({path::ControlKind::CantileverPosition, z}, guess);
      if (!sum.ok && j > 1) { // the extrapolation overshot: from the last state itself
        guess = u;
        ++r.newton_solves;
        sum = solver.solve({path::ControlKind::CantileverPosition, z}, guess);
      }
      if (!sum.ok) { ok = false; why = sum.message; break; }
      u_prev = u;
      u = guess;
      z_prev = z;
    }
    if (ok && done(u, "from point " + std::to_string(k0) + " in " + std::to_string(n) + " substeps")) return r;
  }
  r.how = "every start failed (last: " + why + ")";
  return r;
}

SampledCurve sample_curve(path::EquilibriumSolver& solver, const model::Model& m, const path::ForceCurve& curve,
                          const std::vector<double>& delta_c, const std::string& label, Eigen::VectorXd* last_u) {
  SampledCurve s;
  s.label = label;
  s.buckling_known = true;
  if (curve.buckling.found) s.buckling_delta_c = curve.buckling.delta_c * m.scales.length;
  if (last_u) last_u->resize(0);
  const double L = m.scales.length, Fs = m.scales.force();
  for (size_t k = 0; k < delta_c.size(); ++k) {
    const double d = delta_c[k] / L;
    ExactSolve ex = solve_at_delta_c(solver, curve, d, &m);
    std::optional<path::Observables> ob;
    double err = 0.0;
    if (ex.ok) {
      ob = ex.obs;
    } else {
      ex.u.resize(0);
      ob = interpolate(curve, d);
      if (!ob) throw std::runtime_error(label + ": Delta_C = " + std::to_string(delta_c[k]) +
                                        " m is outside the traced curve");
      const size_t i = first_bracket(curve, d);
      err = i > 0 ? interpolation_error(curve, i, d) * Fs : 0.0;
      ++s.interpolated;
    }
    push_observables(s, m, delta_c[k], *ob);
    s.interpolated_at.push_back(!ex.ok);
    s.interpolation_error.push_back(err);
    s.how.push_back(ex.how);
    if (last_u && k + 1 == delta_c.size()) *last_u = ex.u;
  }
  return s;
}

int restrict_range(SampledCurve& c, double lo, double hi) {
  SampledCurve r = c;
  r.delta_c.clear();
  r.force.clear();
  r.gas_pressure.clear();
  for (auto& e : r.energies) e.clear();
  int dropped = 0;
  for (size_t i = 0; i < c.delta_c.size(); ++i) {
    if (c.delta_c[i] < lo || c.delta_c[i] > hi) { ++dropped; continue; }
    r.delta_c.push_back(c.delta_c[i]);
    r.force.push_back(c.force[i]);
    if (!c.gas_pressure.empty()) r.gas_pressure.push_back(c.gas_pressure[i]);
    for (int k = 0; k < 5; ++k)
      if (!c.energies[k].empty()) r.energies[k].push_back(c.energies[k][i]);
  }
  c = std::move(r);
  return dropped;
}

namespace {
double point_polyline(double r, double z, const path::Profile& p) {
  double best = INFINITY;
  const size_t n = std::min(p.r.size(), p.z.size());
  if (n == 1) return std::hypot(r - p.r[0], z - p.z[0]);
  for (size_t i = 1; i < n; ++i) {
    const double ax = p.r[i - 1], az = p.z[i - 1], bx = p.r[i], bz = p.z[i];
    const double dx = bx - ax, dz = bz - az, l2 = dx * dx + dz * dz;
    double t = l2 > 0 ? ((r - ax) * dx + (z - az) * dz) / l2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    best = std::min({best, std::hypot(r - (ax + t * dx), z - (az + t * dz)), std::hypot(r - ax, z - az),
                     std::hypot(r - bx, z - bz)}); // the vertices too: exactly 0 on a shared point
  }
  return best;
}
} // namespace

namespace {
/// (r, z) of profile p at undeformed arclength x: cubic Lagrange through the four nearest samples.
std::pair<double, double> at_s0(const path::Profile& p, double x) {
  const size_t n = p.s0.size();
  size_t i = std::upper_bound(p.s0.begin(), p.s0.end(), x) - p.s0.begin(); // p.s0[i-1] <= x < p.s0[i]
  size_t lo = i >= 2 ? i - 2 : 0;
  if (lo + 4 > n) lo = n >= 4 ? n - 4 : 0;
  const size_t hi = std::min(n, lo + 4);
  double r = 0, z = 0;
  for (size_t j = lo; j < hi; ++j) {
    double w = 1;
    for (size_t k = lo; k < hi; ++k)
      if (k != j) w *= (x - p.s0[k]) / (p.s0[j] - p.s0[k]);
    r += w * p.r[j];
    z += w * p.z[j];
  }
  return {r, z};
}
bool usable_s0(const path::Profile& p) {
  if (p.s0.size() < 4 || p.s0.size() != p.r.size() || p.s0.size() != p.z.size()) return false;
  for (size_t i = 1; i < p.s0.size(); ++i)
    if (!(p.s0[i] > p.s0[i - 1])) return false;
  return true;
}
} // namespace

double profile_distance(const path::Profile& a, const path::Profile& b) {
  if (a.r.empty() || b.r.empty()) throw std::runtime_error("profile_distance: empty profile");
  double d = 0;
  if (usable_s0(a) && usable_s0(b)) {
    // Distance between the same material points (same undeformed arclength s0), the other
    // profile interpolated to fourth order: free of the chord error of the sampled meridians.
    auto one_way = [&d](const path::Profile& p, const path::Profile& q) {
      for (size_t i = 0; i < p.s0.size(); ++i) {
        if (p.s0[i] < q.s0.front() || p.s0[i] > q.s0.back()) continue;
        const auto [r, z] = at_s0(q, p.s0[i]);
        d = std::max(d, std::hypot(p.r[i] - r, p.z[i] - z));
      }
    };
    one_way(a, b);
    one_way(b, a);
    return d;
  }
  // Without a common parametrisation: symmetric Hausdorff distance, point to polyline.
  for (size_t i = 0; i < std::min(a.r.size(), a.z.size()); ++i) d = std::max(d, point_polyline(a.r[i], a.z[i], b));
  for (size_t i = 0; i < std::min(b.r.size(), b.z.size()); ++i) d = std::max(d, point_polyline(b.r[i], b.z[i], a));
  return d;
}

CurveComparison compare_curves(const SampledCurve& a, const SampledCurve& b, double tolerance) {
  if (a.delta_c.size() != b.delta_c.size())
    throw std::invalid_argument("compare_curves: the curves are sampled at different Delta_C values");
  for (size_t i = 0; i < a.delta_c.size(); ++i)
    if (std::abs(a.delta_c[i] - b.delta_c[i]) > 1e-12 * std::max(1.0, std::abs(a.delta_c[i])))
      throw std::invalid_argument("compare_curves: the curves are sampled at different Delta_C values");
  CurveComparison c;
  c.a_label = a.label;
  c.b_label = b.label;
  c.tolerance = tolerance;
  c.delta_c = a.delta_c;
  c.force_a = a.force;
  c.force_b = b.force;
  if (!a.delta_c.empty()) c.shape_at_delta_c = a.delta_c.back();
  for (size_t i = 0; i < a.force.size(); ++i)
    c.f_scale = std::max({c.f_scale, std::abs(a.force[i]), std::abs(b.force[i])});
  auto flag = [](const SampledCurve& s, size_t i) { return i < s.interpolated_at.size() && s.interpolated_at[i]; };
  auto ierr = [](const SampledCurve& s, size_t i) {
    return i < s.interpolation_error.size() ? s.interpolation_error[i] : 0.0;
  };
  for (size_t i = 0; i < a.force.size(); ++i) {
    const double df = std::abs(a.force[i] - b.force[i]);
    const bool interp = flag(a, i) || flag(b, i);
    const double allow = tolerance * c.f_scale + ierr(a, i) + ierr(b, i);
    c.interpolated.push_back(interp);
    c.allowance.push_back(allow);
    if (interp) ++c.interpolated_points;
    if (i == 0 || df > c.max_df) { c.max_df = df; c.max_df_at = a.delta_c[i]; }
    if (df > allow) {
      c.within_allowance = false;
      if (!c.parting_delta_c) c.parting_delta_c = a.delta_c[i];
    }
  }
  c.max_df_rel = c.f_scale > 0 ? c.max_df / c.f_scale : 0.0;
  c.buckling_known_a = a.buckling_known;
  c.buckling_known_b = b.buckling_known;
  c.buckling_a = a.buckling_delta_c;
  c.buckling_b = b.buckling_delta_c;
  auto diff = [&](const std::string& name, const std::string& unit, const std::vector<double>& x,
                  const std::vector<double>& y) {
    QuantityDiff q;
    q.name = name;
    q.unit = unit;
    q.available = !x.empty() && x.size() == y.size();
    if (q.available)
      for (size_t i = 0; i < x.size(); ++i) {
        q.scale = std::max({q.scale, std::abs(x[i]), std::abs(y[i])});
        const double d = std::abs(x[i] - y[i]);
        if (i == 0 || d > q.max_abs) { q.max_abs = d; q.at_delta_c = a.delta_c[i]; }
      }
    q.rel = q.scale > 0 ? q.max_abs / q.scale : 0.0;
    c.others.push_back(q);
  };
  diff("P_G", "Pa", a.gas_pressure, b.gas_pressure);
  for (int k = 0; k < 5; ++k) diff(energy_names()[k], "J", a.energies[k], b.energies[k]);
  return c;
}

namespace {
nlohmann::json compare_opt(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); }
} // namespace

nlohmann::json to_json(const CurveComparison& c) {
  nlohmann::json j;
  j["a"] = c.a_label;
  j["b"] = c.b_label;
  j["compared_at"] = c.interpolated_points == 0
                        ? "common Delta_C values, each curve solved exactly at z_cs = z_cs(F=0) - Delta_C"
                        : "common Delta_C values, each curve solved exactly at z_cs = z_cs(F=0) - Delta_C except "
                          "the points marked interpolated (linear along the traced curve; their estimated "
                          "interpolation error is added to the allowance)";
  j["interpolated_points"] = c.interpolated_points;
  j["points"] = c.delta_c.size();
  j["tolerance_rel_force"] = c.tolerance;
  j["agree"] = c.agree();
  j["force_scale_N"] = c.f_scale;
  j["max_abs_dF_N"] = c.max_df;
  j["max_dF_rel"] = c.max_df_rel;
  j["max_dF_at_delta_c_m"] = c.max_df_at;
  j["parting_delta_c_m"] = compare_opt(c.parting_delta_c);
  j["buckling"] = {{"a_delta_c_m", c.buckling_known_a ? compare_opt(c.buckling_a) : nlohmann::json("unknown")},
                   {"b_delta_c_m", c.buckling_known_b ? compare_opt(c.buckling_b) : nlohmann::json("unknown")},
                   {"difference_m", (c.buckling_a && c.buckling_b) ? nlohmann::json(*c.buckling_b - *c.buckling_a)
                                                                   : nlohmann::json(nullptr)}};
  j["shape"] = {{"max_distance_m", compare_opt(c.shape_distance)}, {"at_delta_c_m", c.shape_at_delta_c}};
  for (const auto& q : c.others)
    j["differences"][q.name] = q.available ? nlohmann::json{{"max_abs", q.max_abs}, {"unit", q.unit}, {"scale", q.scale},
                                                            {"rel", q.rel}, {"at_delta_c_m", q.at_delta_c}}
                                           : nlohmann::json("not available");
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = 0; i < c.delta_c.size(); ++i) {
    nlohmann::json r = {{"delta_c_m", c.delta_c[i]}, {"force_a_N", c.force_a[i]}, {"force_b_N", c.force_b[i]}};
    if (i < c.interpolated.size()) {
      r["interpolated"] = static_cast<bool>(c.interpolated[i]);
      r["allowance_N"] = c.allowance[i];
    }
    rows.push_back(r);
  }
  j["curve"] = rows;
  return j;
}

std::string format_report(const CurveComparison& c) {
  std::ostringstream os;
  char buf[256];
  std::snprintf(buf, sizeof buf, "  %12s  %14s  %14s  %12s\n", "Delta_C [nm]", ("F " + c.a_label + " [nN]").c_str(),
                ("F " + c.b_label + " [nN]").c_str(), "dF/F_max");
  os << buf;
  const double tol = c.tolerance * c.f_scale;
  for (size_t i = 0; i < c.delta_c.size(); ++i) {
    const double df = c.force_b[i] - c.force_a[i];
    const bool interp = i < c.interpolated.size() && c.interpolated[i];
    const double allow = i < c.allowance.size() ? c.allowance[i] : tol;
    std::string mark = std::abs(df) > allow ? "  *" : "";
    if (interp) {
      char ib[96];
      std::snprintf(ib, sizeof ib, "  (interpolated, allowance %.3g %% of F_max)", c.f_scale > 0 ? 100 * allow / c.f_scale : 0.0);
      mark += ib;
    }
    std::snprintf(buf, sizeof buf, "  %12.2f  %14.6g  %14.6g  %12.2e%s\n", c.delta_c[i] * 1e9, c.force_a[i] * 1e9,
                  c.force_b[i] * 1e9, c.f_scale > 0 ? df / c.f_scale : 0.0, mark.c_str());
    os << buf;
  }
  std::snprintf(buf, sizeof buf, "  tolerance: |dF| <= %.3g %% of F_max = %.4g nN (* marks points beyond it)\n",
                100 * c.tolerance, tol * 1e9);
  os << buf;
  if (c.interpolated_points > 0) {
    std::snprintf(buf, sizeof buf,
                  "  %d of %zu points interpolated linearly along a traced curve (the exact solve failed from every "
                  "start); at those the allowance is the tolerance plus the estimated interpolation error\n",
                  c.interpolated_points, c.delta_c.size());
    os << buf;
  }
  std::snprintf(buf, sizeof buf, "  largest |dF| = %.4g nN = %.4g %% of F_max (%.4g nN) at Delta_C = %.2f nm\n",
                c.max_df * 1e9, 100 * c.max_df_rel, c.f_scale * 1e9, c.max_df_at * 1e9);
  os << buf;
  if (c.parting_delta_c)
    std::snprintf(buf, sizeof buf, "  the curves part at Delta_C = %.2f nm (first point with |dF| above its allowance)\n",
                  *c.parting_delta_c * 1e9);
  else
    std::snprintf(buf, sizeof buf, "  the curves do not part: |dF| within the allowance at every point\n");
  os << buf;
  auto bk = [](bool known, const std::optional<double>& x) {
    char b[64];
    if (!known) return std::string("unknown");
    if (!x) return std::string("none");
    std::snprintf(b, sizeof b, "%.2f nm", *x * 1e9);
    return std::string(b);
  };
  os << "  buckling Delta_C: " << c.a_label << " " << bk(c.buckling_known_a, c.buckling_a) << ", " << c.b_label << " "
     << bk(c.buckling_known_b, c.buckling_b);
  if (c.buckling_a && c.buckling_b) {
    std::snprintf(buf, sizeof buf, ", difference %.3g nm", (*c.buckling_b - *c.buckling_a) * 1e9);
    os << buf;
  }
  os << "\n";
  if (c.shape_distance)
    std::snprintf(buf, sizeof buf, "  largest shape difference at Delta_C = %.2f nm: %.4g nm\n", c.shape_at_delta_c * 1e9,
                  *c.shape_distance * 1e9);
  else
    std::snprintf(buf, sizeof buf, "  shape difference: not available\n");
  os << buf;
  for (const auto& q : c.others) {
    if (q.available)
      std::snprintf(buf, sizeof buf, "  %-9s largest |d| = %.4g %s (%.3g of its largest value %.4g %s) at Delta_C = %.2f nm\n",
                    q.name.c_str(), q.max_abs, q.unit.c_str(), q.rel, q.scale, q.unit.c_str(), q.at_delta_c * 1e9);
    else
      std::snprintf(buf, sizeof buf, "  %-9s not available\n", q.name.c_str());
    os << buf;
  }
  return os.str();
}

SampledCurve read_force_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::string line, header;
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3); // a UTF-8 byte-order mark
    const std::string t = lower_trim(line);
    if (t.empty() || t[0] == '#') continue;
    header = line;
    break;
  }
  if (header.empty()) throw std::runtime_error(path + ": no header row; " + kAllowed);
  while (!header.empty() && (header.back() == '\r' || header.back() == '\n')) header.pop_back();
  char sep = ',';
  if (header.find(',') == std::string::npos) {
    if (header.find(';') != std::string::npos) sep = ';';
    else if (header.find('\t') != std::string::npos) sep = '\t';
  }
  const auto cells = split(header, sep);
  const std::string shown = printable(header);
  int col_d = -1, col_f = -1;
  double fac_d = 1, fac_f = 1;
  for (size_t i = 0; i < cells.size(); ++i) {
    std::string name, unit;
    name_and_unit(cells[i], name, unit);
    const bool isd = is_deformation_name(name), isf = is_force_name(name);
    if (!isd && !isf) continue;
    if ((isd && col_d >= 0) || (isf && col_f >= 0)) continue; // the first of each wins
    const auto fac = isd ? length_factor(unit) : force_factor(unit);
    if (!fac)
      throw std::runtime_error(path + ": header '" + shown + "': column '" + printable(lower_trim(cells[i])) + "' has " +
                               (unit.empty() ? std::string("no unit") : "unknown unit '" + printable(unit) + "'") + "; " + kAllowed);
    if (isd) { col_d = static_cast<int>(i); fac_d = *fac; }
    else { col_f = static_cast<int>(i); fac_f = *fac; }
  }
  if (col_d < 0 || col_f < 0)
    throw std::runtime_error(path + ": header '" + shown + "': cannot identify the " +
                             (col_d < 0 ? std::string("deformation") : std::string("force")) + " column; " + kAllowed);
  std::vector<std::pair<double, double>> pts;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string t = lower_trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto v = split(line, sep);
    auto num = [&](int col) {
      if (col >= static_cast<int>(v.size()))
        throw std::runtime_error(path + " line " + std::to_string(lineno) + ": missing column '" +
                                 printable(lower_trim(cells[col])) + "' (header '" + shown + "')");
      const std::string s = lower_trim(v[col]);
      char* end = nullptr;
      const double x = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(x))
        throw std::runtime_error(path + " line " + std::to_string(lineno) + ", column '" + lower_trim(cells[col]) +
                                 "': cannot parse '" + printable(s) + "' as a finite number (header '" + shown + "')");
      return x;
    };
    pts.emplace_back(num(col_d) * fac_d, num(col_f) * fac_f);
  }
  if (pts.empty()) throw std::runtime_error(path + ": no data rows after the header '" + shown + "'");
  std::stable_sort(pts.begin(), pts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  SampledCurve s;
  s.label = std::filesystem::path(path).filename().string();
  for (const auto& [d, F] : pts) {
    s.delta_c.push_back(d);
    s.force.push_back(F);
  }
  return s;
}

} // namespace afm::analysis
