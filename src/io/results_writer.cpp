#include "io/results_writer.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace afm::io {
namespace {

std::string law_name(model::LawKind k) {
  switch (k) {
    case model::LawKind::NeoHookean: return "neo-hookean";
    case model::LawKind::MooneyRivlin: return "mooney-rivlin";
    case model::LawKind::Skalak: return "skalak";
    case model::LawKind::Hookean: return "hookean";
  }
  return "?";
}
std::string potential_name(model::PotentialKind k) {
  switch (k) {
    case model::PotentialKind::AttractiveRepulsive: return "attractive-repulsive";
    case model::PotentialKind::Hamaker: return "hamaker";
    case model::PotentialKind::None: return "none";
  }
  return "?";
}
nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

std::string shape_name(model::WallShape s) {
  switch (s) {
    case model::WallShape::Flat: return "flat";
    case model::WallShape::Sphere: return "sphere";
    case model::WallShape::Paraboloid: return "paraboloid";
    case model::WallShape::Ellipsoid: return "ellipsoid";
  }
  return "?";
}

nlohmann::json wall_json(const model::WallSpec& w) {
  return {{"shape", shape_name(w.shape)},
          {"tip_radius_m", w.tip_radius},
          {"tip_semi_axis_radial_m", w.tip_semi_axis_radial},
          {"tip_semi_axis_vertical_m", w.tip_semi_axis_vertical},
          {"potential", potential_name(w.potential)},
          {"w0_N_per_m", w.w0},
          {"delta_a_m", w.delta_a},
          {"hamaker_J", w.hamaker}};
}

nlohmann::json effects_json(const model::EffectsSpec& e) {
  const auto& me = e.measurement;
  return {{"yield_stress_Pa", opt(e.yield_stress)},
          {"yield_moment_N", opt(e.yield_moment)},
          {"prestretch", e.prestretch},
          {"drainage_compliance_m3_per_Pa", e.drainage_compliance},
          {"cantilever_stiffness_N_per_m", opt(me.cantilever_stiffness)},
          {"contact_offset_m", me.contact_offset},
          {"force_offset_N", me.force_offset},
          {"force_tilt_N_per_m", me.force_tilt},
          {"sensitivity_scale", me.sensitivity_scale}};
}

void check_finite(const std::vector<double>& row, const std::string& what) {
  for (double v : row)
    if (!std::isfinite(v)) throw std::runtime_error("refusing to write a non-finite value in " + what);
}

std::string format_row(const std::vector<double>& row) {
  std::ostringstream os;
  os << std::setprecision(10);
  for (size_t i = 0; i < row.size(); ++i) os << (i ? "," : "") << row[i];
  return os.str();
}

} // namespace

std::string finite_text(const std::string& text) {
  static const std::regex nonfinite(R"((^|[^A-Za-z0-9_])[-+]?(nan|inf|infinity)(\([^)]*\))?(?![A-Za-z0-9_]))",
                                    std::regex::icase);
  return std::regex_replace(text, nonfinite, "$1non-finite");
}

const std::vector<std::string>& curve_columns() {
  static const std::vector<std::string> cols = {
      "z_cs_m", "delta_c_m", "force_N", "force_equator_N", "gas_pressure_Pa", "overpressure_Pa",
      "volume_m3", "pole_curvature_per_m", "contact_radius_m", "pole_gap_m", "W_stretch_J", "W_bend_J",
      "W_int_J", "W_gas_J", "W_surface_J", "ring_contact", "solve_flags"};
  return cols;
}

std::vector<double> curve_row(const model::Model& m, const path::CurvePoint& p) {
  const auto& s = m.scales;
  const auto& o = p.obs;
  const double L = s.length;
  return {o.z_cs * L, p.delta_c * L, o.force * s.force(), o.force_equator * s.force(),
          (m.fluid.PA + o.overpressure) * s.pressure(), o.overpressure * s.pressure(), o.volume * L * L * L,
          o.pole_curvature / L, o.contact_radius * L, o.pole_gap * L, o.W_stretch * s.energy(),
          o.W_bend * s.energy(), o.W_int * s.energy(), o.W_gas * s.energy(), o.W_surface * s.energy(),
          o.ring_contact ? 1.0 : 0.0, static_cast<double>(p.solve_flags)};
}

const std::vector<std::string>& measured_columns() {
  static const std::vector<std::string> cols = {"delta_measured_m", "force_measured_N"};
  return cols;
}

std::vector<ExtraColumn> measured_extra_columns(const model::Model& m, const path::ForceCurve& c,
                                                const model::MeasurementEffects& me) {
  if (!me.any()) return {};
  std::vector<ExtraColumn> out{{measured_columns()[0], {}}, {measured_columns()[1], {}}};
  for (const auto& p : c.points) {
    const model::MeasuredPoint q = model::measure(me, p.delta_c * m.scales.length, p.obs.force * m.scales.force());
    out[0].values.push_back(q.delta);
    out[1].values.push_back(q.force);
  }
  return out;
}

void write_text_atomically(const std::string& path, const std::string& text) {
  // Unique per process, thread and call: parallel workers (fit/estimate of a folder, sweeps)
  // may write the same path at once.
  static std::atomic<unsigned long> calls{0};
  const std::string tmp = path + ".part-" + std::to_string(::getpid()) + "-" +
                          std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id())) + "-" +
                          std::to_string(calls++);
  bool written = false;
  {
    std::ofstream f(tmp, std::ios::binary);
    if (f) {
      f << text;
      f.flush();
      written = static_cast<bool>(f);
    }
  }
  if (!written || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
  }
}

void write_curve_csv(const std::string& path, const model::Model& m, const path::ForceCurve& c,
                     const std::vector<ExtraColumn>& extra) {
  std::ostringstream os;
  const auto& cols = curve_columns();
  for (size_t i = 0; i < cols.size(); ++i) os << (i ? "," : "") << cols[i];
  for (const auto& e : extra) {
    if (e.values.size() != c.points.size())
      throw std::logic_error("write_curve_csv: column " + e.name + " has " + std::to_string(e.values.size()) +
                             " values for " + std::to_string(c.points.size()) + " points");
    os << "," << e.name;
  }
  os << "\n";
  std::string previous;
  for (size_t i = 0; i < c.points.size(); ++i) {
    const auto& p = c.points[i];
    auto row = curve_row(m, p);
    for (const auto& e : extra) row.push_back(e.values[i]);
    check_finite(row, path);
    std::string line = format_row(row);
    if (line == previous) continue; // the same equilibrium recorded twice (the end of the curve)
    os << line << "\n";
    previous = std::move(line);
  }
  write_text_atomically(path, os.str());
}

void write_approach_csv(const std::string& path, const model::Model& m, const path::ForceCurve& c) {
  std::ostringstream os;
  const auto& cols = curve_columns();
  for (size_t i = 0; i < cols.size(); ++i) os << (i ? "," : "") << cols[i];
  os << "\n";
  for (const auto& p : c.approach) {
    const auto row = curve_row(m, p);
    check_finite(row, path);
    os << format_row(row) << "\n";
  }
  write_text_atomically(path, os.str());
}

nlohmann::json snapshots_metadata(const model::Model& m, const std::vector<path::Snapshot>& snaps,
                                  const std::vector<std::string>& files) {
  using nlohmann::json;
  const double L = m.scales.length;
  json a = json::array();
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const auto& s = snaps[k];
    a.push_back({{"requested_delta_c_m", s.requested * L},
                 {"delta_c_m", s.at * L},
                 {"exact", s.exact},
                 {"file", s.written && k < files.size() ? json(files[k]) : json(nullptr)},
                 {"failure", s.failure.empty() ? json(nullptr) : json(finite_text(s.failure))}});
  }
  return a;
}

void write_profile_csv(const std::string& path, const model::Model& m, const path::Profile& p) {
  std::ostringstream os;
  os << "s0,r_m,z_m,tau_s_N_per_m,tau_phi_N_per_m,Pi_cantilever_Pa,Pi_substrate_Pa,"
        "Pi_cantilever_hat,Pi_substrate_hat\n";
  const double L = m.scales.length, T = m.scales.tension, P = m.scales.pressure();
  // eqn (12): Pi^ = Pi deltaA / w0 with the cantilever's potential (1 when it has no such scale)
  const auto& pot = m.cantilever.potential;
  const double pi_hat = pot.kind == model::PotentialKind::AttractiveRepulsive ? pot.dA / pot.W0 : 1.0;
  for (size_t i = 0; i < p.s0.size(); ++i) {
    const std::vector<double> row = {p.s0[i], p.r[i] * L, p.z[i] * L, p.tau_s[i] * T, p.tau_phi[i] * T,
                                     p.Pi_cantilever[i] * P, p.Pi_substrate[i] * P,
                                     p.Pi_cantilever[i] * pi_hat, p.Pi_substrate[i] * pi_hat};
    check_finite(row, path);
    os << format_row(row) << "\n";
  }
  write_text_atomically(path, os.str());
}

nlohmann::json metadata(const model::Case& cs, const model::Model& m, const path::ForceCurve& c,
                        const RunInfo& info) {
  using nlohmann::json;
  const double L = m.scales.length, F = m.scales.force();
  json j;
  j["case"] = {
      {"name", cs.name},
      {"source", cs.source},
      {"shell",
       {{"radius_m", cs.shell.radius},
        {"law", law_name(cs.shell.law)},
        {"youngs_modulus_Pa", opt(cs.shell.youngs_modulus)},
        {"thickness_m", opt(cs.shell.thickness)},
        {"area_dilatation_modulus_N_per_m", m.scales.tension},
        {"bending_modulus_N_m", m.bending.kb * m.scales.energy()},
        {"poisson_ratio", cs.shell.poisson_ratio},
        {"mooney_rivlin_b", cs.shell.mooney_rivlin_b},
        {"skalak_c", cs.shell.skalak_c},
        {"surface_tension_N_per_m", cs.shell.surface_tension}}},
      {"fluid",
       {{"kind", cs.fluid.kind == model::FluidKind::Gas ? "gas" : "liquid"},
        {"polytropic_exponent", cs.fluid.polytropic_exponent},
        {"ambient_pressure_Pa", cs.fluid.ambient_pressure}}},
      {"effects", effects_json(cs.effects)},
      {"cantilever", wall_json(cs.cantilever)},
      {"substrate", wall_json(cs.substrate)},
      {"run",
       {{"max_deformation_m", cs.run.max_deformation},
        {"points", cs.run.points},
        {"continuation", cs.run.continuation == model::ContinuationKind::Arclength ? "arclength" : "natural"}}}};
  j["continuation_used"] = c.continuation == path::Continuation::Arclength ? "arclength" : "natural";
  j["dimensionless_groups"] = {{"kb_hat", m.groups.kb_hat},     {"PA_hat", m.groups.PA_hat},
                               {"gamma_hat", m.groups.gamma_hat}, {"W0_hat", m.groups.W0_hat},
                               {"A_hat", m.groups.A_hat},       {"deltaA_hat", m.groups.dA_hat}};
  {
    // what the physical effects make of the model (docs/effects.md)
    const double T0 = m.unloaded_tension();
    j["effects"] = {
        {"plastic_moment_N", m.bending.plastic() ? json(m.bending.m_p * F) : json(nullptr)},
        {"stress_free_radius_m", L / m.law.prestretch},
        {"unloaded_tension_N_per_m", T0 * m.scales.tension},
        {"prestress_overpressure_Pa", 2.0 * T0 * m.scales.pressure()},
        {"unloaded_overpressure_Pa", (m.fluid.P0 - m.fluid.PA) * m.scales.pressure()},
        {"drainage_compliance_hat", m.fluid.drainage}};
  }
  j["scales"] = {{"length_m", L}, {"tension_N_per_m", m.scales.tension}, {"force_N", F},
                 {"energy_J", m.scales.energy()}, {"pressure_Pa", m.scales.pressure()}};
  auto event = [&](const path::CurveEvent& e) {
    return e.found ? json{{"delta_c_m", e.delta_c * L}, {"force_N", e.force * F}} : json(nullptr);
  };
  j["buckling"] = event(c.buckling);
  j["buckling_criterion"] =
      "end of the linear (Reissner) branch: the start of the first interval whose slope dF/dDelta_C falls "
      "below 70% of the largest slope so far, confirmed once the contact becomes a ring around a dimple "
      "(pole gap above the smallest cantilever gap by more than the potential's range)";
  j["first_ring_contact"] = event(c.ring_contact);
  j["pole_curvature_sign_change"] = event(c.curvature_sign_change);
  json lp = json::array();
  for (double d : c.limit_points) lp.push_back(d * L);
  j["limit_points_delta_c_m"] = lp;
  j["zero_force_z_cs_m"] = c.z_cs_zero * L;
  j["points"] = c.points.size();
  j["status"] = c.complete ? "complete" : "stopped";
  j["reason"] = finite_text(c.reason);
  j["solver"] = {{"name", info.solver}, {"settings", info.solver_settings},
                 {"solves", c.solves}, {"failed_solves", c.failed_solves}, {"seconds", info.seconds}};
  int loosened = 0, retried = 0, rescued = 0;
  for (const auto& p : c.points) {
    loosened += (p.solve_flags & path::kSolveLoosened) != 0;
    retried += (p.solve_flags & path::kSolveRetried) != 0;
    rescued += (p.solve_flags & path::kSolveRescued) != 0;
  }
  j["solve_flags"] = {{"loosened_points", loosened}, {"retried_points", retried}, {"rescued_points", rescued},
                      {"bits", "curve.csv solve_flags: 1 accepted above the nominal tolerance (inside the solver's "
                               "acceptance band), 2 solved again from the last point after the predicted guess "
                               "failed, 4 solved only by the solver's fallback mode; 0 a clean solve"}};
  const auto bound = [](auto v) { return v > 0 ? json(v) : json(nullptr); };
  j["budget"] = {{"max_solves", bound(cs.run.max_solves)}, {"time_limit_s", bound(cs.run.time_limit)},
                 {"solve_time_limit_s", bound(cs.run.solve_time_limit)},
                 {"stopped_by", c.budget_stop == path::BudgetStop::None ? json(nullptr)
                                                                        : json(path::budget_stop_name(c.budget_stop))}};
  return j;
}

} // namespace afm::io
