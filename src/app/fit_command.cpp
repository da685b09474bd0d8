// `afmshell fit DATA --case CASE --free KEY[,KEY...] [--range FROM:TO] [--fix-contact] --out DIR`:
// the simulated curve fitted to a measured one (analysis/fit.hpp, docs/fitting.md); writes
// DIR/fit.json, DIR/fit.csv and DIR/fit.png.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "analysis/deformation_data.hpp"
#include "analysis/fit.hpp"
#include "app/commands.hpp"
#include "app/curve_batch.hpp"
#include "app/data_options.hpp"
#include "app/progress_line.hpp"
#include "app/run_folder.hpp"
#include "app/run_overrides.hpp"
#include "app/run_plot.hpp"
#include "io/case_file.hpp"
#include "io/results_writer.hpp"

#ifndef AFM_PLOT_SCRIPT
#define AFM_PLOT_SCRIPT ""
#endif

namespace afm::app {
namespace {

struct FitCli {
  std::vector<std::string> data;
  std::string case_path, out, range, start = "estimate", route = "auto", jacobian = "fd";
  std::vector<std::string> free;
  bool fix_contact = false, plot = true, quiet = false;
  int max_iterations = 50, threads = 0, profile_points = 4;
  RunOverrides run;
  std::shared_ptr<DataCli> data_options = std::make_shared<DataCli>();
};

/// Points of each simulated curve unless --points says otherwise: Steffen interpolation over 40
/// points is within 1e-6 of F_max of a 400-point curve (Definity to 300 nm; docs/fitting.md).
constexpr int kCurvePoints = 40;

/// validation/plot_fit.py, next to the curve plotter the build names.
std::string plot_script() {
  const std::filesystem::path curve(AFM_PLOT_SCRIPT);
  return curve.empty() ? "" : (curve.parent_path() / "plot_fit.py").string();
}

void print_summary(const analysis::FitResult& r, const std::string& dir, double secs) {
  std::printf("  status: %s (%s)\n", r.status.c_str(), io::finite_text(r.reason).c_str());
  for (const auto& v : r.values) {
    std::printf("  %-24s = %.5g", v.name.c_str(), v.value);
    if (v.stderr_) std::printf(" +- %.2g", *v.stderr_);
    std::printf("  (start %.4g, SI)\n", v.start);
  }
  if (r.stats.n > 0)
    std::printf("  %d rows, Delta_C %.4g..%.4g nm: R^2 = %.6f, rms = %.3g N, noise = %.3g N (%s), AIC = %.2f, BIC = %.2f\n",
                r.stats.n, r.range_m[0] * 1e9, r.range_m[1] * 1e9, r.stats.r2, r.stats.rms, r.noise_N,
                r.noise_source.c_str(), r.stats.aic, r.stats.bic);
  std::printf("  %d iterations, %d curves (%d trial curves failed), %.1f s\n", r.iterations, r.curves, r.failed_curves, secs);
  for (const auto& n : r.notes) std::printf("  note: %s\n", n.c_str());
  std::printf("  wrote %s/fit.json, fit.csv\n", dir.c_str());
}

analysis::FitOptions fit_options(const FitCli& o, const model::Case& c) {
  analysis::FitOptions fo;
  fo.free = o.free;
  fo.fit_contact = !o.fix_contact;
  if (!o.range.empty()) fo.range = analysis::parse_range(o.range, "--range");
  fo.max_iterations = o.max_iterations;
  fo.profile_points = o.profile_points;
  fo.start = o.start;
  fo.route = o.route;
  fo.curve_points = o.run.points.empty() ? kCurvePoints : c.run.points;
  if (o.jacobian == "ift") {
    std::vector<std::string> keys;
    for (const auto& k : o.free) keys.push_back(analysis::free_parameter(c, k).key);
    fo.source = analysis::implicit_derivative_source(keys);
  } else if (o.jacobian != "fd") {
    throw std::invalid_argument("--jacobian " + o.jacobian + ": allowed: fd, ift");
  }
  return fo;
}

/// What fit.json holds besides fit_json: the data, the Jacobian, the solver.
void describe_run(nlohmann::json& j, const FitCli& o, const analysis::DeformationData& data, const model::Case& c,
                  const analysis::FitOptions& fo) {
  j["case"] = o.case_path;
  j["data"] = {{"source", data.source}, {"kind", data.kind}, {"rows", data.delta_c.size()}, {"notes", data.notes},
               {"quantity", "Delta_C: cantilever travel from the contact point, both poles (as curve.csv's delta_c_m)"}};
  if (!data.contact.is_null()) j["data"]["contact"] = data.contact;
  j["jacobian"] = o.jacobian == "ift" ? "implicit-function theorem along the curve (sim::curve_derivatives)"
                                      : "forward differences of whole curves, step 1e-4 in ln|p|";
  j["solver"] = {{"solver", c.run.solver == model::SolverKind::Fem ? "fem" : "shooting"},
                 {"integrator", c.run.integrator}, {"points", fo.curve_points}};
}

/// DATA is a folder or several files: one fit each, fits.csv and fits.json (app/curve_batch.hpp).
int run_fit_batch(const FitCli& o, const std::vector<BatchFile>& files) {
  model::Case c = io::read_case(o.case_path);
  apply_overrides(c, o.run);
  const analysis::FitOptions fo = fit_options(o, c);
  const analysis::DeformationOptions dopt = deformation_options(*o.data_options);
  BatchSpec spec = batch_spec("fit", "fits", o);
  const std::vector<std::string> free = analysis::check_fit_request(c, fo);
  spec.properties = free;
  spec.properties.push_back("contact_offset_m");
  spec.metrics = {"r2", "rms_N", "noise_N", "noise_source", "reduced_chi2", "aic", "bic", "points", "parameters",
                  "iterations", "curves", "failed_curves", "route"};
  spec.ok_status = {"converged"};
  spec.settings = {{"free", free}, {"fix_contact", o.fix_contact}, {"range", o.range}, {"start", o.start},
                   {"route", o.route}, {"max_iterations", o.max_iterations}, {"profile_points", o.profile_points}, {"jacobian", o.jacobian},
                   {"points", fo.curve_points}};
  const auto read = [&](const std::filesystem::path& p) { return analysis::read_deformation_data(p, c, dopt); };
  const auto job = [&](const analysis::DeformationData& data) {
    nlohmann::json j = analysis::fit_json(analysis::fit(data, c, fo));
    describe_run(j, o, data, c, fo);
    return j;
  };
  return run_batch(spec, files, read, job);
}

int run_fit(const FitCli& o) {
  if (const auto files = batch_files(o.data)) return run_fit_batch(o, *files);
  model::Case c = io::read_case(o.case_path);
  apply_overrides(c, o.run);
  const analysis::DeformationData data =
      analysis::read_deformation_data(o.data[0], c, deformation_options(*o.data_options));
  analysis::FitOptions fo = fit_options(o, c);
  RunFolder folder(o.out, {"fit.json", "fit.csv", "fit.png"});
  ProgressLine progress(!o.quiet && isatty(STDERR_FILENO), c.run.max_deformation);
  fo.progress = [&](int curves, int iteration, double rms) {
    char line[160];
    std::snprintf(line, sizeof line, "%3d curves, %2d iterations, rms %.3g N", curves, iteration, rms);
    progress.show(line);
  };
  if (!o.quiet)
    std::printf("afmshell fit: %s to %s (%zu rows, %s), free: %s%s\n", c.name.c_str(), data.source.c_str(),
                data.delta_c.size(), data.kind.c_str(), CLI::detail::join(o.free, ",").c_str(),
                o.fix_contact ? "" : ", contact shift");
  const auto t0 = std::chrono::steady_clock::now();
  const analysis::FitResult r = analysis::fit(data, c, fo);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j = analysis::fit_json(r);
  describe_run(j, o, data, c, fo);
  j["seconds"] = secs;
  io::write_text_atomically(folder.path("fit.csv"), analysis::fit_csv(r));
  io::write_text_atomically(folder.path("fit.json"), j.dump(2) + "\n");
  if (!o.quiet) print_summary(r, folder.dir(), secs);
  if (o.plot && r.stats.n > 0) {
    const PlotOutcome p = run_plot("/usr/bin/python3", plot_script(), folder.staging());
    if (p.ran && !o.quiet) std::printf("  plot: %s/fit.png\n", folder.dir().c_str());
    if (!p.ran) std::fprintf(stderr, "afmshell fit: plot failed (%s); the fit's files are complete\n", p.why.c_str());
  }
  folder.commit();
  if (!r.converged()) std::fprintf(stderr, "afmshell fit: %s: %s\n", r.status.c_str(), r.reason.c_str());
  return r.converged() ? 0 : 3;
}

void add_fit_command(CLI::App& app) {
  auto o = std::make_shared<FitCli>();
  CLI::App* sub = app.add_subcommand(
      "fit", "Fit the simulated curve of CASE to measured DATA (two-column Delta_C, F or an instrument file) by "
             "trust-region Levenberg-Marquardt over the --free case keys and a contact-point shift: writes "
             "DIR/fit.json (estimates, standard errors, correlations, R^2, AIC, BIC, the chi^2 profile along the "
             "weakest direction, the spring constant's effect), DIR/fit.csv and DIR/fit.png. Exit code 0 converged, "
             "2 bad input, 3 failed or not converged (the reason is printed and in fit.json).");
  sub->add_option("data", o->data, "DATA: two-column Delta_C,F CSV (units in the names) or an instrument file; a "
                                   "folder of them, or several files, for one fit each: OUT/fits.csv, fits.json")
      ->required();
  sub->add_option("--case", o->case_path, "case file: the model and the start of the fixed keys")->required()->check(CLI::ExistingFile);
  sub->add_option("--free", o->free, "case keys to fit, comma-separated (youngs_modulus, thickness, "
                                     "area_dilatation_modulus, bending_modulus, w0, ...)")
      ->required()->delimiter(',');
  sub->add_option("--range", o->range, "Delta_C of the fitted rows, FROM:TO (\"0:150nm\", \":1.2um\", \"-10nm:\"; a "
                                       "bare number takes the other end's unit)");
  sub->add_flag("--fix-contact", o->fix_contact, "no contact-point shift: F_model(Delta_C) instead of F_model(Delta_C + d0)");
  sub->add_option("--out,-o", o->out, "output directory")->required();
  sub->add_option("--max-iterations", o->max_iterations, "Levenberg-Marquardt iterations (1..10000, default 50)");
  sub->add_option("--profile-points", o->profile_points, "curves of the chi^2 profile along the weakest direction, at "
                                                         "+-1, +-2, ... sigma (0..20, default 4; 0: no profile)");
  sub->add_option("--start", o->start, "estimate (the paper's estimators, else the case's values) | case");
  sub->add_option("--route", o->route, "the estimators' route for the start (afmshell estimate --route)");
  sub->add_option("--jacobian", o->jacobian, "fd (forward differences of whole curves, default) | ift (the curve's "
                                             "implicit-function derivatives; contact branch only)");
  sub->add_option("--solver", o->run.solver, "override [run] solver: shooting | fem");
  sub->add_option("--integrator", o->run.integrator, "override [run] integrator: cvodes | odeint");
  sub->add_option("--points", o->run.points, "points of each simulated curve (default 40, not the case's [run] points)");
  sub->add_option("--tolerance", o->run.tolerance, "override [run] tolerance");
  add_data_options(sub, o->data_options);
  sub->add_option("--threads,-j", o->threads, "a folder of curves: worker threads (default 0: the machine's hardware threads)");
  sub->add_flag("!--no-plot", o->plot, "do not call validation/plot_fit.py");
  sub->add_flag("--quiet,-q", o->quiet, "print nothing but errors and the reason a fit failed");
  sub->callback([o]() {
    const int rc = run_fit(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

} // namespace

const bool registered = register_command(50, add_fit_command);

} // namespace afm::app
