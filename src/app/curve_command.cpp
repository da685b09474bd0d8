// `afmshell curve`: trace one force-deformation curve and write it in SI units.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/solver_factory.hpp"
#include "io/case_file.hpp"
#include "io/results_writer.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "fem/fem_solver.hpp"
#include "shooting/multiple_shooting.hpp"

#ifndef AFM_PLOT_SCRIPT
#define AFM_PLOT_SCRIPT ""
#endif

namespace afm::app {
namespace {

struct CurveOptions {
  std::string case_path;
  std::string out_dir;
  std::string solver;
  std::string integrator;
  std::string continuation; ///< natural | arclength; empty: the case's [run] continuation
  int points = 0;
  double tolerance = 0;
  int segments = -1;
  int elements = 0; ///< FEM elements; > 0 overrides segments (the FEM reads them as its element count)
  bool plot = true;
  bool quiet = false;
  bool verbose = false;
};

std::string nm_label(double meters) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0fnm", meters * 1e9);
  return buf;
}

int run_curve(CurveOptions o) {
  model::Case c = io::read_case(o.case_path);
  if (!o.solver.empty()) {
    if (o.solver == "shooting") c.run.solver = model::SolverKind::Shooting;
    else if (o.solver == "fem") c.run.solver = model::SolverKind::Fem;
    else throw std::invalid_argument("--solver " + o.solver + ": allowed: shooting, fem");
  }
  if (!o.integrator.empty()) c.run.integrator = o.integrator;
  if (!o.continuation.empty()) {
    if (o.continuation == "natural") c.run.continuation = model::ContinuationKind::Natural;
    else if (o.continuation == "arclength") c.run.continuation = model::ContinuationKind::Arclength;
    else throw std::invalid_argument("--continuation " + o.continuation + ": allowed: natural, arclength");
  }
  if (o.points > 0) c.run.points = o.points;
  if (o.tolerance > 0) c.run.tolerance = o.tolerance;
  if (o.segments >= 0) c.run.segments = o.segments;
  const model::Model m = model::make_model(c);
  nlohmann::json settings;
  auto solver = make_solver(m, c, settings);

  if (o.out_dir.empty()) o.out_dir = "out/" + c.name;
  std::filesystem::create_directories(o.out_dir + "/shapes");

  const double L = m.scales.length, Fs = m.scales.force();
  path::PathSettings ps;
  ps.max_deformation = c.run.max_deformation / L;
  if (c.run.max_force) ps.max_force = *c.run.max_force / Fs;
  ps.points = c.run.points;
  ps.continuation = c.run.continuation == model::ContinuationKind::Arclength ? path::Continuation::Arclength
                                                                             : path::Continuation::Natural;
  ps.solver_for = homotopy_solvers(c);
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  if (tty)
    ps.progress = [&](double frac, const path::Observables& ob) {
      std::fprintf(stderr, "\r  %5.1f%%  Delta_C = %8.2f nm  F = %10.4g nN   ", 100.0 * frac,
                   frac * c.run.max_deformation * 1e9, ob.force * Fs * 1e9);
    };
  if (o.verbose) ps.log = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
  if (!o.quiet)
    std::printf("afmshell curve: %s  (kb^ = %.3g, PA^ = %.3g, W0^ = %.3g, %s solver, %d unknowns)\n",
                c.name.c_str(), m.groups.kb_hat, m.groups.PA_hat, m.groups.W0_hat, solver->name().c_str(),
                settings["unknowns"].get<int>());
  const auto t0 = std::chrono::steady_clock::now();
  const path::ForceCurve curve = path::trace_curve(*solver, m, ps);
  if (tty) std::fprintf(stderr, "\n");

  std::vector<double> snaps = c.run.snapshots;
  if (snaps.empty())
    for (double f : {0.25, 0.5, 0.75, 1.0}) snaps.push_back(f * c.run.max_deformation);
  std::vector<double> snaps_hat;
  for (double d : snaps) snaps_hat.push_back(d / L);
  const auto profiles = path::snapshot_profiles(*solver, curve, snaps_hat);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  io::write_curve_csv(o.out_dir + "/curve.csv", m, curve);
  for (const auto& [d, prof] : profiles)
    io::write_profile_csv(o.out_dir + "/shapes/shape_" + nm_label(d * L) + ".csv", m, prof);
  io::RunInfo info{solver->name(), settings, secs};
  io::write_text_atomically(o.out_dir + "/metadata.json", io::metadata(c, m, curve, info).dump(2) + "\n");

  if (!o.quiet) {
    double fmax = 0;
    for (const auto& p : curve.points) fmax = std::max(fmax, p.obs.force);
    std::printf("  status: %s (%s)\n", curve.complete ? "complete" : "stopped", curve.reason.c_str());
    std::printf("  %zu points up to Delta_C = %.1f nm, F_max = %.4g nN, %.2f s (%d solves)\n", curve.points.size(),
                curve.points.empty() ? 0.0 : curve.points.back().delta_c * L * 1e9, fmax * Fs * 1e9, secs, curve.solves);
    if (curve.buckling.found)
      std::printf("  buckling at Delta_C = %.1f nm (F = %.4g nN)\n", curve.buckling.delta_c * L * 1e9,
                  curve.buckling.force * Fs * 1e9);
    else
      std::printf("  no buckling up to the end of the curve\n");
    if (!curve.limit_points.empty()) {
      std::printf("  %zu limit point(s) (Delta_C reverses) at Delta_C =", curve.limit_points.size());
      for (double d : curve.limit_points) std::printf(" %.2f", d * L * 1e9);
      std::printf(" nm\n");
    }
    if (curve.ring_contact.found)
      std::printf("  contact first a ring at Delta_C = %.1f nm\n", curve.ring_contact.delta_c * L * 1e9);
    if (curve.curvature_sign_change.found)
      std::printf("  pole curvature changes sign at Delta_C = %.1f nm (not a buckling point)\n",
                  curve.curvature_sign_change.delta_c * L * 1e9);
    std::printf("  wrote %s/curve.csv, metadata.json, shapes/ (%zu)\n", o.out_dir.c_str(), profiles.size());
  }
  if (o.plot && !curve.points.empty()) {
    const std::string script = AFM_PLOT_SCRIPT;
    if (!script.empty() && std::filesystem::exists(script) && std::filesystem::exists("/usr/bin/python3")) {
      const std::string cmd = "/usr/bin/python3 '" + script + "' '" + o.out_dir + "'";
      if (std::system(cmd.c_str()) == 0 && !o.quiet) std::printf("  plot: %s/curve.png\n", o.out_dir.c_str());
    } else if (!o.quiet) {
      std::printf("  plot skipped (validation/plot_curve.py or /usr/bin/python3 with matplotlib not found)\n");
    }
  }
  return curve.complete ? 0 : 3;
}

} // namespace

void add_curve_command(CLI::App& app) {
  auto opts = std::make_shared<CurveOptions>();
  CLI::App* sub = app.add_subcommand(
      "curve", "Trace the force-deformation curve of one case: writes DIR/curve.csv (SI units), "
               "DIR/metadata.json, DIR/shapes/*.csv and DIR/curve.png. Exit code 3 when the curve "
               "stopped before max_deformation (the reason is in metadata.json).");
  sub->add_option("case", opts->case_path, "case file (TOML, SI units; see cases/)")->required()->check(CLI::ExistingFile);
  sub->add_option("--out,-o", opts->out_dir, "output directory (default out/<case name>)");
  sub->add_option("--solver", opts->solver, "override [run] solver: shooting | fem");
  sub->add_option("--integrator", opts->integrator, "override [run] integrator: cvodes | odeint");
  sub->add_option("--continuation", opts->continuation,
                  "override [run] continuation: natural (pole-height steps) | arclength (pseudo-arclength "
                  "steps in (solution, z_cs), passing folds in z_cs; limit points in metadata.json)");
  sub->add_option("--points", opts->points, "override [run] points (points on the contact branch)");
  sub->add_option("--tolerance", opts->tolerance, "override [run] tolerance (relative, segment integration)");
  sub->add_option("--segments", opts->segments, "override [run] segments (0 = automatic)");
  sub->add_option("--elements", opts->elements, "number of FEM elements (solver fem; default 400)")
      ->check(CLI::Range(4, 20000));
  sub->add_flag("!--no-plot", opts->plot, "do not call validation/plot_curve.py");
  sub->add_flag("--quiet,-q", opts->quiet, "print nothing but errors");
  sub->add_flag("--verbose,-v", opts->verbose, "log every equilibrium solve of the path following to stderr");
  sub->callback([opts]() {
    if (opts->elements > 0) opts->segments = opts->elements;
    const int rc = run_curve(*opts);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

} // namespace afm::app
