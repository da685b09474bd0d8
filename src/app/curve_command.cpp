// `afmshell curve`: trace one force-deformation curve and write it in SI units.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/mesh_check.hpp"
#include "app/progress_line.hpp"
#include "app/run_folder.hpp"
#include "app/run_overrides.hpp"
#include "app/run_plot.hpp"
#include "sim/solver_factory.hpp"
#include "app/watchdog.hpp"
#include "io/asymptotes_writer.hpp"
#include "io/case_file.hpp"
#include "io/results_writer.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "sim/case_keys.hpp"
#include "sim/curve_derivatives.hpp"

#ifndef AFM_PLOT_SCRIPT
#define AFM_PLOT_SCRIPT ""
#endif

namespace afm::app {
namespace {

struct CurveOptions {
  std::string case_path;
  std::string out_dir;
  RunOverrides run;
  double solve_timeout = -1; ///< overrides [run] solve_time_limit where >= 0 [s]
  bool plot = true;
  bool quiet = false;
  bool verbose = false;
  std::string derivatives; ///< KEY[,KEY...]: dF_d<KEY> columns
};

const std::vector<std::string> kOwned{"curve.csv", "approach.csv", "asymptotes.csv", "metadata.json", "shapes",
                                      "curve.png", "shapes.png"};

/// Set by SIGINT / SIGTERM during the path following: the curve stops at its next solve and
/// what it has is written (a second signal ends the process: the handlers reset themselves).
std::atomic<bool> interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void on_interrupt(int) { interrupted.store(true); }

/// Catches SIGINT and SIGTERM while it lives.
class InterruptScope {
 public:
  InterruptScope() {
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

std::string nm_label(double meters) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0fnm", meters * 1e9);
  return buf;
}

void print_summary(const std::string& dir, const model::Model& m, const path::ForceCurve& curve, double secs,
                   std::size_t shapes) {
  const double L = m.scales.length, Fs = m.scales.force();
  double fmax = 0;
  for (const auto& p : curve.points) fmax = std::max(fmax, p.obs.force);
  std::printf("  status: %s (%s)\n", curve.complete ? "complete" : "stopped", io::finite_text(curve.reason).c_str());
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
  std::printf("  wrote %s/curve.csv, %sasymptotes.csv, metadata.json, shapes/ (%zu)\n", dir.c_str(),
              curve.approach.empty() ? "" : "approach.csv, ", shapes);
}

/// Draws the staged run; a failed plot is said on stderr and leaves the exit code alone.
void plot(const RunFolder& folder, bool quiet) {
  const PlotOutcome p = run_plot("/usr/bin/python3", AFM_PLOT_SCRIPT, folder.staging());
  if (p.ran) {
    if (!quiet) std::printf("  plot: %s/curve.png\n", folder.dir().c_str());
    return;
  }
  std::fprintf(stderr, "afmshell curve: plot failed (%s); the curve and its files are complete, the exit code is "
                       "the curve's\n", p.why.c_str());
}

int run_curve(CurveOptions o) {
  model::Case c = io::read_case(o.case_path);
  apply_overrides(c, o.run);
  if (o.solve_timeout >= 0) c.run.solve_time_limit = o.solve_timeout;
  const model::Model m = model::make_model(c);
  const std::vector<std::string> dkeys = sim::parse_key_list(o.derivatives, c, "--derivatives");
  nlohmann::json settings;
  auto solver = sim::make_solver(m, c, settings, sim::derivatives_need_pole_to_pole(c, dkeys));
  const std::string mesh_note =
      check_fem_mesh(*solver, m,
                     o.run.elements.empty() ? "FEM elements ([run] segments = " + std::to_string(c.run.segments) + ", 0 = 400)"
                                            : "--elements " + o.run.elements);
  if (!mesh_note.empty()) std::fprintf(stderr, "afmshell curve: %s\n", mesh_note.c_str());

  if (o.out_dir.empty()) o.out_dir = "out/" + c.name;
  RunFolder folder(o.out_dir, kOwned);
  std::filesystem::create_directories(folder.path("shapes"));

  const double L = m.scales.length, Fs = m.scales.force();
  path::PathSettings ps = sim::path_settings(c, m);
  // The solvers end a solve at solve_time_limit themselves (path::SolveInterrupt) and the curve
  // so far is written; the watchdog is the last resort for one stuck inside a single pass.
  const double last_resort = c.run.solve_time_limit > 0 ? 2.0 * c.run.solve_time_limit + 30.0 : 0.0;
  auto watchdog = std::make_unique<Watchdog>(last_resort, [&] {
    std::fprintf(stderr, "\nafmshell curve: stopped: no equilibrium solve returned within %g s (twice "
                         "solve_time_limit + 30 s); nothing written to %s\n", last_resort, folder.dir().c_str());
    folder.abandon();
  });
  ProgressLine progress(!o.quiet && isatty(STDERR_FILENO), c.run.max_deformation);
  ps.progress = [&](double frac, const path::Observables& ob) {
    watchdog->beat();
    progress.update(frac, ob.force * Fs);
  };
  ps.log = [&](const std::string& line) {
    watchdog->beat();
    if (o.verbose) std::fprintf(stderr, "  %s\n", line.c_str());
  };
  if (!o.quiet)
    std::printf("afmshell curve: %s  (kb^ = %.3g, PA^ = %.3g, W0^ = %.3g, %s solver, %d unknowns)\n",
                c.name.c_str(), m.groups.kb_hat, m.groups.PA_hat, m.groups.W0_hat, solver->name().c_str(),
                settings["unknowns"].get<int>());
  const auto t0 = std::chrono::steady_clock::now();
  ps.budget.cancel = &interrupted;
  auto interrupts = std::make_unique<InterruptScope>();
  path::ForceCurve curve = path::trace_curve(*solver, m, ps);
  if (curve.budget_stop == path::BudgetStop::Cancelled)
    curve.reason = "interrupted (SIGINT or SIGTERM) after " + std::to_string(curve.solves) + " solves; " +
                   std::to_string(curve.points.size()) + " points kept";

  watchdog->beat();
  std::vector<io::ExtraColumn> extra;
  std::string derivative_error;
  if (!dkeys.empty() && curve.budget_stop == path::BudgetStop::Cancelled) {
    derivative_error = "not computed: the run was interrupted";
  } else if (!dkeys.empty() && !curve.points.empty()) {
    try {
      const sim::CurveDerivatives d = sim::curve_derivatives(c, *solver, curve, dkeys);
      for (std::size_t k = 0; k < dkeys.size(); ++k) extra.push_back({"dF_d" + dkeys[k], d.dforce[k]});
    } catch (const std::runtime_error& e) {
      derivative_error = e.what();
      std::fprintf(stderr, "afmshell curve: %s; curve.csv is written without the dF_d columns\n", e.what());
    }
  }
  for (auto& col : io::measured_extra_columns(m, curve, c.effects.measurement)) extra.push_back(std::move(col));
  watchdog->beat();
  std::vector<double> snaps_hat;
  for (double d : c.run.snapshots) snaps_hat.push_back(d / L);
  // A curve stopped on its budget solves nothing more: its snapshots are its own points' shapes.
  const auto profiles =
      path::snapshot_profiles(*solver, m, curve, snaps_hat, curve.budget_stop == path::BudgetStop::None);
  watchdog.reset(); // the solves are done: from here on nothing may remove the staged run
  interrupts.reset(); // and a signal ends the process as it would have without afmshell
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  io::write_curve_csv(folder.path("curve.csv"), m, curve, extra);
  io::write_asymptotes_csv(folder.path("asymptotes.csv"), m, curve);
  if (!curve.approach.empty()) io::write_approach_csv(folder.path("approach.csv"), m, curve);
  std::vector<std::string> shape_files;
  std::size_t shapes_written = 0;
  for (const auto& snap : profiles) {
    shape_files.push_back(snap.written ? "shapes/shape_" + nm_label(snap.at * L) + ".csv" : "");
    if (!snap.written) continue;
    io::write_profile_csv(folder.path(shape_files.back()), m, snap.profile);
    ++shapes_written;
  }
  io::RunInfo info{solver->name(), settings, secs};
  nlohmann::json meta = io::metadata(c, m, curve, info);
  meta["asymptotes"] = io::asymptotes_metadata(m);
  meta["snapshots"] = io::snapshots_metadata(m, profiles, shape_files);
  if (!dkeys.empty()) {
    meta["derivatives"] = {{"keys", dkeys},
                           {"columns", "dF_d<KEY>: dF/dKEY at fixed Delta_C [N per SI unit of the key], implicit-function "
                                       "theorem on the converged equations (docs/derivatives.md)"},
                           {"error", derivative_error.empty() ? nlohmann::json(nullptr) : nlohmann::json(derivative_error)}};
  }
  io::write_text_atomically(folder.path("metadata.json"), meta.dump(2) + "\n");

  if (!o.quiet) print_summary(folder.dir(), m, curve, secs, shapes_written);
  else if (!curve.complete)
    std::fprintf(stderr, "afmshell curve: stopped: %s\n", io::finite_text(curve.reason).c_str());
  for (const auto& snap : profiles) {
    if (snap.failure.empty() || curve.budget_stop != path::BudgetStop::None) continue; // budget: in metadata.json
    std::fprintf(stderr, "afmshell curve: snapshot at Delta_C = %.1f nm: %s%s\n", snap.requested * L * 1e9,
                 io::finite_text(snap.failure).c_str(),
                 snap.written ? " (the nearest point's shape is written instead)" : "");
  }
  if (o.plot && !curve.points.empty()) plot(folder, o.quiet);
  folder.commit();
  return curve.complete && derivative_error.empty() ? 0 : 3;
}

} // namespace

namespace {
void add_curve_command(CLI::App& app) {
  auto opts = std::make_shared<CurveOptions>();
  CLI::App* sub = app.add_subcommand(
      "curve", "Trace the force-deformation curve of one case: writes DIR/curve.csv (SI units), "
               "DIR/metadata.json, DIR/shapes/*.csv and DIR/curve.png. Exit code 0 complete, 2 bad input, "
               "3 when the curve stopped before max_deformation (the reason is printed and in metadata.json).");
  sub->add_option("case", opts->case_path, "case file (TOML, SI units; see cases/)")->required()->check(CLI::ExistingFile);
  sub->add_option("--out,-o", opts->out_dir, "output directory (default out/<case name>)");
  sub->add_option("--solver", opts->run.solver, "override [run] solver: shooting | fem");
  sub->add_option("--integrator", opts->run.integrator, "override [run] integrator: cvodes | odeint");
  sub->add_option("--continuation", opts->run.continuation,
                  "override [run] continuation: natural (pole-height steps) | arclength (pseudo-arclength "
                  "steps in (solution, z_cs), passing folds in z_cs; limit points in metadata.json)");
  sub->add_option("--points", opts->run.points, "override [run] points (points on the contact branch, 2..100000)");
  sub->add_option("--tolerance", opts->run.tolerance,
                  "override [run] tolerance (relative, segment integration, (0, 1e-2])");
  sub->add_option("--segments", opts->run.segments, "override [run] segments (0 = automatic, or 2..2000)");
  sub->add_option("--elements", opts->run.elements,
                  "number of FEM elements (solver fem; 4..20000, default 400; meshes too coarse for the "
                  "bending length are refused)");
  sub->add_option("--max-solves", opts->run.max_solves,
                  "override [run] max_solves: stop the path following after this many equilibrium solves (0 = no "
                  "budget); the curve so far is written, marked stopped, exit code 3");
  sub->add_option("--time-limit", opts->run.time_limit,
                  "override [run] time_limit: stop the path following after this wall time, e.g. 90, \"90 s\", "
                  "\"5 min\" (0 = no budget); the curve so far is written, marked stopped, exit code 3");
  sub->add_option("--solve-timeout", opts->solve_timeout,
                  "override [run] solve_time_limit: seconds one equilibrium solve may take; the solve is ended, "
                  "the curve so far written, exit code 3 (0 = no bound; default 120). A solve that does not "
                  "return within twice that plus 30 s ends the process and writes nothing")
      ->check(CLI::Range(0.0, 1e6));
  sub->add_option("--derivatives", opts->derivatives,
                  "KEY[,KEY...]: add columns dF_d<KEY> to curve.csv, the derivative of the force at fixed Delta_C "
                  "with respect to a case key (N per SI unit): radius, youngs_modulus, thickness, "
                  "area_dilatation_modulus, bending_modulus, poisson_ratio, surface_tension, ambient_pressure, "
                  "polytropic_exponent, w0 | cantilever.w0 | substrate.w0, delta_a, hamaker, tip_radius, ...");
  sub->add_flag("!--no-plot", opts->plot, "do not call validation/plot_curve.py");
  sub->add_flag("--quiet,-q", opts->quiet, "print nothing but errors and the reason a curve stopped");
  sub->add_flag("--verbose,-v", opts->verbose, "log every equilibrium solve of the path following to stderr");
  sub->callback([opts]() {
    const int rc = run_curve(*opts);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

} // namespace

const bool registered = register_command(10, add_curve_command);

} // namespace afm::app
