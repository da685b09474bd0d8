// Times the full-model fit (issue 11 item 4's target: a two-parameter fit of a 100-point lipid
// curve in at most 5 s). Prints a Markdown table.
//   build/bench/bench_fit [repeats]
// The data: the Definity curve (Fig. 7: chi = 0.19 N/m, kb = 5.8e-16 N m) traced with CVODES at
// 200 points, sampled at 100 rows up to Delta_C = 300 nm with 1 % of F_max Gaussian noise (seed
// 1). Fitted: chi and kb with the contact shift free, each simulated curve at 40 points (as
// `afmshell fit` does), from the estimators' start (analysis::estimate, the command's default)
// and from a start 40 % off (chi x 1.4, kb x 0.6); with each integrator and each Jacobian
// source (forward differences of whole curves; the curve's implicit-function derivatives).
// Only analysis::fit is timed, without the chi^2 profile (profile_points = 0: it adds one
// curve per point) and without reading or writing files.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "analysis/fit.hpp"
#include "io/case_file.hpp"
#include "sim/case_keys.hpp"
#include "sim/simulate.hpp"
#include "cpu_time.hpp"

using namespace afm;

namespace {

analysis::DeformationData definity_data(const model::Case& truth) {
  model::Case c = truth;
  c.run.points = 200;
  c.run.max_deformation = 310e-9;
  const sim::SimulatedCurve s = sim::simulate(c);
  analysis::DeformationData d;
  d.source = "definity_fig7, CVODES, 200 points";
  d.kind = "deformation-csv";
  std::mt19937 rng(1);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double fmax = *s.force_at(300e-9);
  for (int i = 1; i <= 100; ++i) {
    const double x = 3e-9 * i;
    d.delta_c.push_back(x);
    d.force.push_back(*s.force_at(x) + 0.01 * fmax * gauss(rng));
  }
  return d;
}

} // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 1;
  const model::Case truth = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  const analysis::DeformationData data = definity_data(truth);
  std::printf("| integrator | start | Jacobian | status | iterations | curves | wall [s] | CPU [s] | chi [N/m] | kb [N m] |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  const std::vector<std::string> keys{"area_dilatation_modulus", "bending_modulus"};
  for (const std::string integrator : {"cvodes", "odeint"})
    for (const std::string start : {"estimate", "40 % off"})
      for (const std::string jacobian : {"fd", "ift"}) {
        model::Case c = truth;
        c.run.integrator = integrator;
        analysis::FitOptions o;
        o.free = keys;
        o.curve_points = 40;
        o.profile_points = 0;
        o.start = start == "estimate" ? "estimate" : "case";
        if (start != "estimate") {
          sim::set_key(c, keys[0], 0.19 * 1.4);
          sim::set_key(c, keys[1], 5.8e-16 * 0.6);
        }
        if (jacobian == "ift") o.source = analysis::implicit_derivative_source(keys);
        double wall = 1e300, cpu = 0;
        analysis::FitResult best;
        for (int r = 0; r < repeats; ++r) {
          const auto t0 = std::chrono::steady_clock::now();
          const double c0 = cpu_seconds();
          analysis::FitResult res = analysis::fit(data, c, o);
          const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (w < wall) wall = w, cpu = cpu_seconds() - c0, best = std::move(res);
        }
        std::printf("| %s | %s | %s | %s | %d | %d | %.2f | %.2f | %.4g | %.4g |\n", integrator.c_str(), start.c_str(),
                    jacobian == "fd" ? "forward differences" : "implicit-function", best.status.c_str(), best.iterations,
                    best.curves, wall, cpu, best.values[0].value, best.values[1].value);
        if (!best.converged()) std::printf("\n  (%s: %s)\n\n", best.status.c_str(), best.reason.c_str());
        std::fflush(stdout);
      }
  return 0;
}
