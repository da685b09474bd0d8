// `afmshell estimate DATA --case CASE [--route NAME] --out DIR`: the paper's analytic
// estimators (section II-B, analysis/estimate.hpp) on a measured curve, to DIR/estimate.json.
#include <cstdio>
#include <memory>

#include "analysis/deformation_data.hpp"
#include "analysis/estimate.hpp"
#include "app/commands.hpp"
#include "app/curve_batch.hpp"
#include "app/data_options.hpp"
#include "app/run_folder.hpp"
#include "io/case_file.hpp"
#include "model/model.hpp"
#include "io/results_writer.hpp"

namespace afm::app {
namespace {

struct EstimateCli {
  std::vector<std::string> data;
  std::string case_path, route = "auto", out;
  bool quiet = false;
  int threads = 0;
  std::shared_ptr<DataCli> data_options = std::make_shared<DataCli>();
};

void print_summary(const analysis::EstimateResult& r, const std::string& dir) {
  std::printf("afmshell estimate: route %s: %s\n", r.route.c_str(), r.ok() ? "ok" : ("failed: " + r.reason).c_str());
  for (const auto& f : r.fits) {
    std::printf("  eqn (%s) %s over Delta_C %.4g..%.4g nm (%d points)", f.law.c_str(), f.form.c_str(), f.range_m[0] * 1e9,
                f.range_m[1] * 1e9, f.points);
    if (f.r2) std::printf(", R^2 = %.5f", *f.r2);
    std::printf("\n");
  }
  for (const auto& [k, v] : r.properties) {
    std::printf("  %s = %.4g", k.c_str(), v.value);
    if (v.stderr_) std::printf(" +- %.2g", *v.stderr_);
    std::printf(" (SI)\n");
  }
  for (const auto& n : r.notes) std::printf("  note: %s\n", n.c_str());
  std::printf("  wrote %s/estimate.json\n", dir.c_str());
}

/// estimate.json: estimate_json and the request, the data, the case.
nlohmann::json estimate_record(const EstimateCli& o, const analysis::EstimateResult& r,
                               const analysis::DeformationData& data) {
  nlohmann::json j = analysis::estimate_json(r);
  j["route_requested"] = o.route;
  j["data"] = {{"source", data.source}, {"kind", data.kind}, {"rows", data.delta_c.size()}, {"notes", data.notes},
               {"quantity", "Delta_C: cantilever travel from the contact point, both poles; Delta = Delta_C / 2 per pole"}};
  if (data.spring_constant) j["data"]["spring_constant_N_per_m"] = *data.spring_constant;
  if (!data.contact.is_null()) j["data"]["contact"] = data.contact;
  j["case"] = o.case_path;
  return j;
}

/// DATA is a folder or several files: one estimate each, estimates.csv and estimates.json.
int run_estimate_batch(const EstimateCli& o, const std::vector<BatchFile>& files) {
  const model::Case c = io::read_case(o.case_path);
  model::make_model(c);
  analysis::check_estimate_route(o.route, c);
  const analysis::DeformationOptions dopt = deformation_options(*o.data_options);
  BatchSpec spec = batch_spec("estimate", "estimates", o);
  // The properties of the case's form first (a failed route has none), then any other a route gives.
  if (c.shell.youngs_modulus && c.shell.thickness) spec.properties = {"youngs_modulus", "thickness"};
  else spec.properties = {"area_dilatation_modulus", "bending_modulus"};
  spec.metrics = {"route", "r2", "rms_N", "noise_N", "noise_source", "aic", "bic"};
  spec.ok_status = {"ok"};
  spec.settings = {{"route", o.route}};
  const auto read = [&](const std::filesystem::path& p) { return analysis::read_deformation_data(p, c, dopt); };
  const auto job = [&](const analysis::DeformationData& data) {
    return estimate_record(o, analysis::estimate(data, c, o.route), data);
  };
  return run_batch(spec, files, read, job);
}

int run_estimate(const EstimateCli& o) {
  if (const auto files = batch_files(o.data)) return run_estimate_batch(o, *files);
  const model::Case c = io::read_case(o.case_path);
  const analysis::DeformationData data =
      analysis::read_deformation_data(o.data[0], c, deformation_options(*o.data_options));
  const analysis::EstimateResult r = analysis::estimate(data, c, o.route);
  const nlohmann::json j = estimate_record(o, r, data);
  RunFolder folder(o.out, {"estimate.json"});
  io::write_text_atomically(folder.path("estimate.json"), j.dump(2) + "\n");
  folder.commit();
  if (!o.quiet) print_summary(r, folder.dir());
  else if (!r.ok()) std::fprintf(stderr, "afmshell estimate: route %s failed: %s\n", r.route.c_str(), r.reason.c_str());
  return r.ok() ? 0 : 3;
}

std::string route_help() {
  std::string s = "auto";
  for (const auto& n : analysis::estimate_routes()) s += " | " + n;
  return s + " (default auto: polymer form with a buckling point reissner+buckling, without reissner; lipid form "
             "reissner+cubic; liquid core cubic)";
}

void add_estimate_command(CLI::App& app) {
  auto o = std::make_shared<EstimateCli>();
  CLI::App* sub = app.add_subcommand(
      "estimate", "The paper's analytic estimators (eqns 13-17) on a measured curve: shell properties from the Reissner "
                  "slope, the buckling point, the Pogorelov or the cubic regime, with the fitted ranges, R^2 and derived "
                  "groups, to DIR/estimate.json. Exit code 2 bad input, 3 when the route cannot be applied to the data "
                  "(estimate.json says why).");
  sub->add_option("data", o->data, "DATA: a two-column Delta_C,F CSV (units in the header) or any file `afmshell import` "
                                   "reads; a folder of them, or several files, for one estimate each: OUT/estimates.csv, "
                                   "estimates.json")
      ->required();
  sub->add_option("--case", o->case_path, "case file: radius, Poisson ratio, fluid, ambient pressure, surface tension "
                                          "are taken as known")->required()->check(CLI::ExistingFile);
  sub->add_option("--route", o->route, route_help());
  sub->add_option("--out,-o", o->out, "output directory")->required();
  add_data_options(sub, o->data_options);
  sub->add_option("--threads,-j", o->threads, "a folder of curves: worker threads (default 0: the machine's hardware threads)");
  sub->add_flag("--quiet,-q", o->quiet, "print nothing but errors and the reason a route failed");
  sub->callback([o]() {
    const int rc = run_estimate(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

} // namespace

const bool registered = register_command(40, add_estimate_command);

} // namespace afm::app
