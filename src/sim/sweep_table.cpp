#include "sim/sweep_table.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "io/results_writer.hpp"
#include "model/asymptotes.hpp"
#include "model/model.hpp"
#include "sim/case_keys.hpp"
#include "sim/simulate.hpp"
#include "sim/sweep_groups.hpp"
#include "sim/sweep_regime.hpp"

namespace afm::sim {
namespace {

std::string table_num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
std::string table_num(const std::optional<double>& v) { return v ? table_num(*v) : ""; }

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch == '\n' || ch == '\r' ? ' ' : ch;
  }
  return out + "\"";
}

/// The inputs a group axis is solved for, as table columns: a pair cantilever.X, substrate.X
/// is the both-walls key X.
std::vector<std::string> solved_columns(const model::Case& base, const SweepAxis& a) {
  std::vector<std::string> in = group_inputs(base, a.key), out;
  for (const std::string& k : in) {
    if (k.starts_with("substrate.") &&
        std::find(in.begin(), in.end(), "cantilever." + k.substr(10)) != in.end())
      continue;
    out.push_back(k.starts_with("cantilever.") &&
                          std::find(in.begin(), in.end(), "substrate." + k.substr(11)) != in.end()
                      ? k.substr(11)
                      : k);
  }
  return out;
}

std::string at_label(double d) {
  char b[48];
  std::snprintf(b, sizeof b, "F_at_%gnm_N", d * 1e9);
  return b;
}

/// The point's model; none when make_model refuses the point's case (a failed point).
std::optional<model::Model> point_model(const model::Case& c) {
  try {
    return model::make_model(c);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

const char* kRegimeRule =
    "local exponent n = dlnF/dlnDelta_C between the points of the contact branch's envelope (Delta_C beyond every "
    "earlier one) with Delta_C >= 5% of its end and F > 0; n_end = exponent of the secant over the last 10%. "
    "Buckling event: reissner>pogorelov, >UP when the last 10% lie past it and n_end >= 1. Else cubic when n >= 1.5 "
    "on every interval from one starting at or below Delta_C = 0.15 R0; else reissner>UP when n_end >= 1.25, "
    "reissner>softening when n_end < 0.8, else reissner. UP = pressure when eqn (16a) (16b for a liquid, 0 for an "
    "isobaric gas) is >= 10% of F at the end (fluid_share_end), else stiffening.";

} // namespace

std::vector<std::string> sweep_header(const SweepSpec& s) {
  std::vector<std::string> h{"point"};
  for (const SweepAxis& a : s.grid.axes) h.push_back(a.key);
  for (const SweepAxis& a : s.grid.axes)
    if (a.group)
      for (const std::string& k : solved_columns(s.base, a)) h.push_back(k);
  for (const char* c : {"model_kb_hat", "model_PA_hat", "model_W0_hat", "model_gamma_hat", "model_dA_hat", "status",
                        "reason", "points", "delta_c_end_m", "delta_c_monotone_m", "buckling_delta_c_m", "buckling_force_N", "regime",
                        "exponent_end", "fluid_share_end", "linear_slope_N_per_m", "linear_end_m", "reissner_slope_13b_N_per_m"})
    h.push_back(c);
  for (double d : s.at_m) h.push_back(at_label(d));
  return h;
}

std::vector<std::string> sweep_row(const SweepSpec& s, const PointRecord& r) {
  std::vector<std::string> row{std::to_string(r.index)};
  for (double v : r.values) row.push_back(table_num(v));
  const model::Case c = point_case(s.base, s.grid, r.index);
  for (const SweepAxis& a : s.grid.axes)
    if (a.group)
      for (const std::string& k : solved_columns(s.base, a)) row.push_back(table_num(get_key(c, k)));
  const std::optional<model::Model> m = point_model(c);
  for (auto g : {&model::Groups::kb_hat, &model::Groups::PA_hat, &model::Groups::W0_hat, &model::Groups::gamma_hat,
                 &model::Groups::dA_hat})
    row.push_back(m ? table_num(m->groups.*g) : "");
  row.push_back(r.status);
  row.push_back(quoted(io::finite_text(r.reason)));
  row.push_back(std::to_string(r.delta_c_m.size()));

  SimulatedCurve curve; // the record's curve, for force_at
  curve.delta_c_m = r.delta_c_m;
  curve.force_N = r.force_N;
  curve.approach_delta_c_m = r.approach_delta_c_m;
  curve.approach_force_N = r.approach_force_N;
  row.push_back(r.delta_c_m.empty() ? "" : table_num(*std::max_element(r.delta_c_m.begin(), r.delta_c_m.end())));
  row.push_back(r.delta_c_m.empty() ? "" : table_num(curve.monotone_end_m()));
  row.push_back(table_num(r.buckling_delta_c_m));
  row.push_back(table_num(r.buckling_force_N));
  const Regime g = m ? classify_regime(r.delta_c_m, r.force_N, r.buckling_delta_c_m, *m, !s.stop_at_buckling) : Regime{};
  row.push_back(g.sequence);
  row.push_back(table_num(g.exponent_end));
  row.push_back(table_num(g.fluid_share));
  row.push_back(table_num(g.linear_slope));
  row.push_back(table_num(g.linear_end));
  // eqn (13b): dF^/dDelta_C^ = 4 sqrt(Y^ kb^), and F / Delta_C = chi F^ / Delta_C^
  row.push_back(m ? table_num(model::asymptotes::reissner_slope_13b(m->groups.kb_hat, m->law.small_strain_youngs()) *
                        m->scales.tension)
                  : "");
  for (double d : s.at_m) row.push_back(table_num(curve.force_at(d)));
  return row;
}

std::string sweep_csv(const SweepSpec& s, const SweepResult& result) {
  const auto line = [](const std::vector<std::string>& cells) {
    std::string t;
    for (std::size_t i = 0; i < cells.size(); ++i) t += (i ? "," : "") + cells[i];
    return t + "\n";
  };
  std::string out = line(sweep_header(s));
  for (const PointRecord& r : result.points) out += line(sweep_row(s, r));
  return out;
}

nlohmann::json sweep_json(const SweepSpec& s, const SweepResult* result) {
  using nlohmann::json;
  const model::Model m = model::make_model(s.base);
  json j;
  j["identity"] = sweep_identity(s);
  j["status"] = "running";
  json c = io::metadata(s.base, m, path::ForceCurve{}, io::RunInfo{})["case"];
  c["dimensionless_groups"] = {{"kb_hat", m.groups.kb_hat},     {"PA_hat", m.groups.PA_hat},
                               {"gamma_hat", m.groups.gamma_hat}, {"W0_hat", m.groups.W0_hat},
                               {"A_hat", m.groups.A_hat},       {"dA_hat", m.groups.dA_hat}};
  c["run"]["integrator"] = s.base.run.integrator;
  c["run"]["solver"] = s.base.run.solver == model::SolverKind::Fem ? "fem" : "shooting";
  c["run"]["tolerance"] = s.base.run.tolerance;
  j["case"] = c;
  json axes = json::array();
  for (const SweepAxis& a : s.grid.axes) {
    json x{{"key", a.key}, {"range", a.range}, {"spacing", a.spacing}, {"values", a.values}};
    if (a.group) {
      x["kind"] = "dimensionless group";
      x["solved_for"] = solved_columns(s.base, a);
      x["statement"] = group_statement(s.base, a.key);
    } else {
      x["kind"] = "case key";
      x["meaning"] = find_key(a.key).meaning;
    }
    axes.push_back(x);
  }
  j["grid"] = {{"points", s.grid.size()},
               {"order", "grid order: the first axis slowest, the last fastest; case keys applied first, then groups"},
               {"axes", axes}};
  j["at_delta_c_m"] = s.at_m;
  j["stop_at"] = s.stop_at_buckling ? "buckling" : "max_deformation";
  j["warm_start"] = s.warm_start ? "chained along the last axis: each point from its predecessor's zero-force state"
                                 : "none: every point from the sphere";
  j["regime_rule"] = kRegimeRule;
  j["columns"] = sweep_header(s);
  if (!result) return j;

  std::map<std::string, int> status, regimes;
  double sum = 0, worst = 0;
  std::size_t computed = 0;
  for (const PointRecord& r : result->points) {
    ++status[r.status];
    const auto pm = point_model(point_case(s.base, s.grid, r.index));
    const std::string seq = pm ? classify_regime(r.delta_c_m, r.force_N, r.buckling_delta_c_m, *pm, !s.stop_at_buckling).sequence : "";
    ++regimes[seq.empty() ? "unclassified" : seq];
    if (!r.resumed) sum += r.seconds, worst = std::max(worst, r.seconds), ++computed;
  }
  j["status"] = "complete";
  j["counts"] = {{"status", status}, {"regime", regimes}};
  j["timings"] = {{"threads", result->threads},
                  {"wall_seconds", result->seconds},
                  {"points_computed", computed},
                  {"points_resumed", result->resumed},
                  {"points_per_second", result->seconds > 0 ? computed / result->seconds : 0.0},
                  {"point_seconds_sum", sum},
                  {"point_seconds_mean", computed ? sum / computed : 0.0},
                  {"point_seconds_max", worst}};
  return j;
}

void write_sweep(const SweepSpec& s, const SweepResult& result) {
  const std::filesystem::path d(s.dir);
  io::write_text_atomically((d / "sweep.csv").string(), sweep_csv(s, result));
  io::write_text_atomically((d / "sweep.json").string(), sweep_json(s, &result).dump(2) + "\n");
}

} // namespace afm::sim
