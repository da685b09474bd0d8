// `afmshell crosscheck`: the shooting and FEM solvers on the same case, or afmshell against a
// force-deformation curve from another code (--against CURVE.csv). The comparison itself is in
// src/analysis/curve_compare.hpp. Exit code 4 when |dF| exceeds the tolerance somewhere.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "analysis/curve_compare.hpp"
#include "app/commands.hpp"
#include "app/crosscheck_derivatives.hpp"
#include "app/mesh_check.hpp"
#include "app/run_overrides.hpp"
#include "app/watchdog.hpp"
#include "sim/case_keys.hpp"
#include "sim/curve_derivatives.hpp"
#include "sim/solver_factory.hpp"
#include "io/case_file.hpp"
#include "io/results_writer.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"

namespace afm::app {
namespace {

struct CrosscheckOptions {
  std::string case_path, out_dir, against, solver;
  std::string elements, points; ///< as typed (checked by io::check_run); empty: the case's
  double tolerance = 5e-3;
  double solve_timeout = 300; ///< seconds without a finished solve before the run ends (0: none)
  std::string derivatives;    ///< KEY[,KEY...]: compare the solvers' dF/dKEY too
  double derivative_tolerance = 1e-2;
};

/// A solver outcome (no contact, nothing to compare): exit code 3, not bad input.
struct Stopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* continuation_name(const path::ForceCurve& c) {
  return c.continuation == path::Continuation::Arclength ? "arclength" : "natural";
}

struct Traced {
  std::unique_ptr<path::EquilibriumSolver> solver;
  path::ForceCurve curve;
  std::string name;
};

Traced trace(const model::Case& c, const model::Model& m, double solve_timeout) {
  Traced t;
  nlohmann::json settings;
  t.solver = sim::make_solver(m, c, settings);
  t.name = t.solver->name();
  path::PathSettings ps = sim::path_settings(c, m); // [run] continuation and budget as `curve` reads them
  Watchdog watchdog(solve_timeout, [solve_timeout] {
    std::fprintf(stderr, "\nafmshell crosscheck: stopped: no equilibrium solve finished within %g s (--solve-timeout)\n",
                 solve_timeout);
  });
  ps.progress = [&](double, const path::Observables&) { watchdog.beat(); };
  ps.log = [&](const std::string&) { watchdog.beat(); };
  t.curve = path::trace_curve(*t.solver, m, ps);
  const double end = t.curve.points.empty() ? 0.0 : t.curve.points.back().delta_c * m.scales.length;
  std::printf("  %-8s (%d unknowns, %s continuation): %s, %zu points up to Delta_C = %.1f nm%s%s\n",
              t.name.c_str(), settings["unknowns"].get<int>(), continuation_name(t.curve), t.curve.complete ? "complete" : "STOPPED", t.curve.points.size(),
              end * 1e9, t.curve.complete ? "" : ": ", t.curve.complete ? "" : io::finite_text(t.curve.reason).c_str());
  return t;
}

/// Samples whose exact solve needed pole-height control or substeps, or failed (and were
/// interpolated), one line each.
void print_solve_notes(const analysis::SampledCurve& s) {
  for (size_t i = 0; i < s.how.size(); ++i) {
    const bool interp = i < s.interpolated_at.size() && s.interpolated_at[i];
    if (!interp && s.how[i].find("substeps") == std::string::npos && s.how[i].find("pole-height") == std::string::npos)
      continue;
    if (interp)
      std::printf("  note: %s at Delta_C = %.2f nm INTERPOLATED along its curve (estimated error %.3g nN): %s\n",
                  s.label.c_str(), s.delta_c[i] * 1e9, s.interpolation_error[i] * 1e9, s.how[i].c_str());
    else
      std::printf("  note: %s at Delta_C = %.2f nm solved %s\n", s.label.c_str(), s.delta_c[i] * 1e9, s.how[i].c_str());
  }
}

/// How messages about the FEM mesh name where its element count came from.
std::string mesh_option(const CrosscheckOptions& o, const model::Case& c) {
  if (!o.elements.empty()) return "--elements " + o.elements;
  return "FEM elements ([run] segments = " + std::to_string(c.run.segments) + ", 0 = 400)";
}

/// Refuses (or warns about) an FEM mesh too coarse before any curve is traced.
void check_mesh(const model::Model& m, const model::Case& c, const std::string& option) {
  if (c.run.solver != model::SolverKind::Fem) return;
  nlohmann::json ignored;
  const std::string note = check_fem_mesh(*sim::make_solver(m, c, ignored), m, option);
  if (!note.empty()) std::fprintf(stderr, "afmshell crosscheck: %s\n", note.c_str());
}

double curve_end(const Traced& t, const model::Model& m) {
  return t.curve.points.empty() ? 0.0 : t.curve.points.back().delta_c * m.scales.length;
}

int run_crosscheck(CrosscheckOptions o) {
  model::Case c = io::read_case(o.case_path);
  apply_overrides(c, RunOverrides{.points = o.points});
  if (o.out_dir.empty()) o.out_dir = "out/" + c.name + "/crosscheck";
  std::optional<analysis::SampledCurve> external;
  if (!o.against.empty()) external = analysis::read_force_csv(o.against); // fail before tracing
  const std::vector<std::string> dkeys = sim::parse_key_list(o.derivatives, c, "--derivatives");
  if (!dkeys.empty() && external) throw std::invalid_argument("--derivatives compares the shooting solver with the FEM; it cannot be used with --against");
  for (const auto& k : dkeys) {
    if (sim::derivatives_need_pole_to_pole(c, {k}))
      throw std::invalid_argument("--derivatives " + k + ": a one-wall key on this symmetric case needs the pole-to-pole "
                                  "shooting solver, which crosscheck does not trace; use w0, delta_a or hamaker (both walls)");
  }
  const model::Model m = model::make_model(c);
  const double L = m.scales.length;
  analysis::CurveComparison cmp;
  nlohmann::json extra;
  std::optional<DerivativeComparison> derivatives;

  if (!external) {
    std::printf("afmshell crosscheck: %s, shooting vs FEM, %d points to Delta_C = %.1f nm\n", c.name.c_str(),
                c.run.points, c.run.max_deformation * 1e9);
    model::Case cs = c, cf = c;
    cs.run.solver = model::SolverKind::Shooting;
    if (c.run.solver != model::SolverKind::Fem) cf.run.segments = 0; // [run] segments are shooting segments
    apply_overrides(cf, RunOverrides{.solver = "fem", .elements = o.elements});
    check_mesh(m, cf, mesh_option(o, cf));
    Traced a = trace(cs, m, o.solve_timeout), b = trace(cf, m, o.solve_timeout);
    const double end = std::min(curve_end(a, m), curve_end(b, m));
    if (end <= 0) throw Stopped("no common contact branch to compare (a curve did not get into contact)");
    const int n = std::max(2, c.run.points);
    std::vector<double> grid;
    for (int k = 1; k <= n; ++k) grid.push_back(end * k / n);
    Eigen::VectorXd ua, ub;
    auto sa = analysis::sample_curve(*a.solver, m, a.curve, grid, a.name, &ua);
    auto sb = analysis::sample_curve(*b.solver, m, b.curve, grid, b.name, &ub);
    cmp = analysis::compare_curves(sa, sb, o.tolerance);
    cmp.shape_at_delta_c = grid.back();
    if (ua.size() > 0 && ub.size() > 0)
      cmp.shape_distance = analysis::profile_distance(a.solver->profile(ua), b.solver->profile(ub)) * L;
    extra = {{"complete", {{a.name, a.curve.complete}, {b.name, b.curve.complete}}},
             {"continuation", {{a.name, continuation_name(a.curve)}, {b.name, continuation_name(b.curve)}}},
             {"limit_points", {{a.name, a.curve.limit_points.size()}, {b.name, b.curve.limit_points.size()}}},
             {"interpolated_samples", {{a.name, sa.interpolated}, {b.name, sb.interpolated}}}};
    print_solve_notes(sa);
    print_solve_notes(sb);
    if (!dkeys.empty()) {
      std::vector<double> dgrid;
      for (std::size_t k = 0; k < grid.size(); k += std::max<std::size_t>(1, grid.size() / 10)) dgrid.push_back(grid[k]);
      try {
        derivatives = compare_derivatives(c, dkeys, {a.solver.get(), &a.curve, a.name, &m},
                                          {b.solver.get(), &b.curve, b.name, &m},
                                          dgrid, o.derivative_tolerance);
      } catch (const std::runtime_error& e) {
        throw Stopped(std::string("--derivatives: ") + e.what());
      }
    }
    if (!a.curve.complete || !b.curve.complete)
      std::printf("  note: a curve stopped early; compared up to Delta_C = %.1f nm only\n", end * 1e9);
  } else {
    apply_overrides(c, RunOverrides{.solver = o.solver.empty() ? "shooting" : o.solver,
                                    .elements = c.run.solver == model::SolverKind::Fem || o.solver == "fem" ? o.elements : ""});
    std::printf("afmshell crosscheck: %s against %s (%zu points read)\n", c.name.c_str(), o.against.c_str(),
                external->delta_c.size());
    check_mesh(m, c, mesh_option(o, c));
    Traced a = trace(c, m, o.solve_timeout);
    const double end = curve_end(a, m);
    const int dropped = analysis::restrict_range(*external, 0.0, end * (1 + 1e-9));
    if (dropped > 0)
      std::printf("  note: %d points of %s outside afmshell's curve (0 to %.1f nm) not compared\n", dropped,
                  o.against.c_str(), end * 1e9);
    if (external->delta_c.empty()) {
      const std::string why = o.against + ": no point within afmshell's curve (0 to " + std::to_string(end * 1e9) + " nm)";
      if (!a.curve.complete) throw Stopped(why);
      throw std::invalid_argument(why);
    }
    auto sa = analysis::sample_curve(*a.solver, m, a.curve, external->delta_c, "afmshell-" + a.name);
    print_solve_notes(sa);
    cmp = analysis::compare_curves(sa, *external, o.tolerance);
    extra = {{"complete", a.curve.complete}, {"continuation", continuation_name(a.curve)},
             {"against", o.against}, {"points_outside_range", dropped},
             {"interpolated_samples", sa.interpolated}};
  }
  std::printf("  compared at common Delta_C values, each afmshell curve solved exactly at z_cs = z_cs(F=0) - Delta_C%s\n",
              cmp.interpolated_points > 0 ? " (except the points marked interpolated)" : "");
  std::cout << analysis::format_report(cmp);
  if (derivatives) std::cout << derivatives->report;
  const bool agree = cmp.agree() && (!derivatives || derivatives->agree);
  std::filesystem::create_directories(o.out_dir);
  nlohmann::json j = analysis::to_json(cmp);
  j["case"] = c.name;
  j["run"] = extra;
  if (derivatives) j["derivatives"] = derivatives->json;
  io::write_text_atomically(o.out_dir + "/crosscheck.json", j.dump(2) + "\n");
  std::printf("  %s; wrote %s/crosscheck.json\n", agree ? "AGREE" : "DISAGREE (exit code 4)", o.out_dir.c_str());
  return agree ? 0 : 4;
}

} // namespace

namespace {
void add_crosscheck_command(CLI::App& app) {
  auto opts = std::make_shared<CrosscheckOptions>();
  CLI::App* sub = app.add_subcommand(
      "crosscheck", "Compare the shooting and FEM solvers on one case, or (--against) afmshell with a "
                    "force-deformation curve from another code; writes DIR/crosscheck.json. Exit code 4 "
                    "when |dF| exceeds the tolerance somewhere.");
  sub->add_option("case", opts->case_path, "case file (TOML, SI units; see cases/)")->required()->check(CLI::ExistingFile);
  sub->add_option("--elements", opts->elements, "number of FEM elements (4..20000, default 400)");
  sub->add_option("--points", opts->points, "override [run] points (curve points and comparison points, 2..100000)");
  sub->add_option("--tolerance", opts->tolerance, "allowed |dF| relative to the largest force (default 0.005)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--out,-o", opts->out_dir, "output directory (default out/<case name>/crosscheck)");
  sub->add_option("--against", opts->against,
                  "CSV with a deformation and a force column, units in the header (delta_c_m,force_N; "
                  "Deformation (nm),Force (nN))")->check(CLI::ExistingFile);
  sub->add_option("--solver", opts->solver, "afmshell solver for --against: shooting (default) | fem");
  sub->add_option("--derivatives", opts->derivatives,
                  "KEY[,KEY...]: also compare the solvers' dF/dKEY at fixed Delta_C (docs/derivatives.md), at 10 of "
                  "the comparison points");
  sub->add_option("--derivative-tolerance", opts->derivative_tolerance,
                  "allowed |d(dF/dKEY)| relative to the largest |dF/dKEY| (default 0.01)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--solve-timeout", opts->solve_timeout,
                  "seconds one equilibrium solve may take before the run stops with exit code 3 (0 = no bound; "
                  "default 300)")
      ->check(CLI::Range(0.0, 1e6));
  sub->callback([opts]() {
    int rc = 0;
    try {
      rc = run_crosscheck(*opts);
    } catch (const Stopped& e) {
      std::fprintf(stderr, "afmshell crosscheck: stopped: %s\n", e.what());
      rc = 3;
    }
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

} // namespace

const bool registered = register_command(20, add_crosscheck_command);

} // namespace afm::app
