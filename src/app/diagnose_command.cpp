// `afmshell diagnose DATA --case CASE [--free KEYS] [--noise N] --out DIR`: where the simulation
// departs from a measured curve, which effect of the library explains it, and how far the gap
// shrinks (analysis/diagnose.hpp, docs/diagnosis.md); writes DIR/diagnosis.json, diagnosis.md,
// diagnosis.csv and diagnosis.png.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "analysis/deformation_data.hpp"
#include "analysis/diagnose.hpp"
#include "app/commands.hpp"
#include "app/data_options.hpp"
#include "app/run_folder.hpp"
#include "app/run_overrides.hpp"
#include "app/run_plot.hpp"
#include "app/usable_cpus.hpp"
#include "io/case_file.hpp"
#include "io/results_writer.hpp"
#include "io/units.hpp"

#ifndef AFM_PLOT_SCRIPT
#define AFM_PLOT_SCRIPT ""
#endif

namespace afm::app {
namespace {

struct DiagnoseCli {
  std::string data, case_path, out, noise;
  std::vector<std::string> free, exclude;
  double trusted = 0.3;
  int points = 40, max_iterations = 30, threads = 0;
  bool plot = true, quiet = false, measurement_only = false;
  RunOverrides run;
  std::shared_ptr<DataCli> data_options = std::make_shared<DataCli>();
};

std::string plot_script() {
  const std::filesystem::path curve(AFM_PLOT_SCRIPT);
  return curve.empty() ? "" : (curve.parent_path() / "plot_diagnosis.py").string();
}

int run_diagnose(const DiagnoseCli& o) {
  model::Case c = io::read_case(o.case_path);
  apply_overrides(c, o.run);
  const analysis::DeformationData data = analysis::read_deformation_data(o.data, c, deformation_options(*o.data_options));
  analysis::DiagnoseOptions d;
  d.free = o.free;
  if (!o.noise.empty()) d.noise = io::parse_quantity(o.noise, io::Dimension::Force, "--noise");
  d.trusted_fraction = o.trusted;
  d.exclude = o.exclude;
  d.physical = !o.measurement_only;
  d.curve_points = o.points;
  d.max_iterations = o.max_iterations;
  d.threads = o.threads > 0 ? o.threads : usable_cpus();
  if (!o.quiet) d.progress = [](const std::string& s) { std::fprintf(stderr, "  %s\n", s.c_str()); };
  RunFolder folder(o.out, {"diagnosis.json", "diagnosis.md", "diagnosis.csv", "diagnosis.png"});
  if (!o.quiet)
    std::printf("afmshell diagnose: %s against %s (%zu rows)\n", c.name.c_str(), data.source.c_str(), data.delta_c.size());
  const analysis::Diagnosis r = analysis::diagnose(data, c, d);
  nlohmann::json j = analysis::diagnosis_json(r);
  j["case"] = o.case_path;
  j["data"] = {{"source", data.source}, {"kind", data.kind}, {"rows", data.delta_c.size()}, {"notes", data.notes}};
  j["solver"] = {{"solver", c.run.solver == model::SolverKind::Fem ? "fem" : "shooting"}, {"integrator", c.run.integrator},
                 {"points", o.points}};
  io::write_text_atomically(folder.path("diagnosis.json"), j.dump(2) + "\n");
  io::write_text_atomically(folder.path("diagnosis.md"), analysis::diagnosis_markdown(r));
  io::write_text_atomically(folder.path("diagnosis.csv"), analysis::diagnosis_csv(r));
  if (!o.quiet) {
    std::printf("  verdict: %s (%s)\n  noise floor %.3g N (%s), %.1f s\n  wrote %s/diagnosis.json, diagnosis.md\n",
                r.verdict.c_str(), r.verdict_reason.c_str(), r.noise_N, r.noise_source.c_str(), r.seconds,
                folder.dir().c_str());
  }
  if (o.plot && r.status == "ok") {
    const PlotOutcome p = run_plot("/usr/bin/python3", plot_script(), folder.staging());
    if (!p.ran) std::fprintf(stderr, "afmshell diagnose: plot failed (%s); the other files are complete\n", p.why.c_str());
  }
  folder.commit();
  if (r.status != "ok") std::fprintf(stderr, "afmshell diagnose: %s: %s\n", r.status.c_str(), r.reason.c_str());
  return r.status == "ok" ? 0 : 3;
}

void add_diagnose_command(CLI::App& app) {
  auto o = std::make_shared<DiagnoseCli>();
  CLI::App* sub = app.add_subcommand(
      "diagnose", "Diagnose the gap between CASE's simulated curve and measured DATA: the base fit on the trusted "
                  "small-deformation part, the onset of the gap (change point against the noise floor), every effect "
                  "of the library refitted and ranked (AIC, BIC, likelihood-ratio test), the verdict (an effect, "
                  "none, unexplained). Writes DIR/diagnosis.json, diagnosis.md, diagnosis.csv, diagnosis.png. Exit "
                  "code 0 diagnosed, 2 bad input, 3 the base fit failed.");
  sub->add_option("data", o->data, "DATA: two-column Delta_C,F CSV (units in the names) or an instrument file")->required();
  sub->add_option("--case", o->case_path, "case file: geometry, fluid, claimed law and potential")->required()->check(CLI::ExistingFile);
  sub->add_option("--free", o->free, "base keys (default: the moduli of the case's form)")->delimiter(',');
  sub->add_option("--noise", o->noise, "noise floor of the force (\"0.2 nN\"; default: from the data)");
  sub->add_option("--trusted", o->trusted, "the trusted part: Delta_C up to this fraction of the largest (default 0.3)");
  sub->add_option("--exclude", o->exclude, "effects left out of the library (leave-one-out)")->delimiter(',');
  sub->add_flag("--measurement-only", o->measurement_only, "only the measurement effects (no new solves)");
  sub->add_option("--out,-o", o->out, "output directory")->required();
  sub->add_option("--points", o->points, "points of each simulated curve (default 40)");
  sub->add_option("--max-iterations", o->max_iterations, "Levenberg-Marquardt iterations per fit (default 30)");
  sub->add_option("--threads,-j", o->threads, "candidates refitted at once (default 0: the CPUs this process may use)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--solver", o->run.solver, "override [run] solver: shooting | fem");
  sub->add_option("--integrator", o->run.integrator, "override [run] integrator: cvodes | odeint");
  add_data_options(sub, o->data_options);
  sub->add_flag("!--no-plot", o->plot, "do not call validation/plot_diagnosis.py");
  sub->add_flag("--quiet,-q", o->quiet, "print nothing but errors");
  sub->callback([o]() {
    const int rc = run_diagnose(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

} // namespace

const bool registered = register_command(60, add_diagnose_command);

} // namespace afm::app
