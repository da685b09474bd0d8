// The CVODES segment integrator's work on one case (issue 9): one full curve with the case's
// own [run] settings and the solver of `afmshell curve` (sim::make_solver), then the Newton work
// (Jacobian passes, assembled Jacobians, residual passes, solves rescued by the accurate mode)
// and the CPU time; with a third argument the curve (Delta_C [m], F [N]) is written there.
//   build/bench/bench_cvodes STEM [cvodes|odeint] [curve.csv] [points]
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "io/case_file.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "shooting/multiple_shooting.hpp"
#include "sim/solver_factory.hpp"
#include "cpu_time.hpp"

using namespace afm;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_cvodes STEM [cvodes|odeint] [curve.csv] [points]\n");
    return 2;
  }
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/" + argv[1] + ".toml");
  if (argc > 2) c.run.integrator = argv[2];
  if (argc > 4) c.run.points = std::stoi(argv[4]);
  const model::Model m = model::make_model(c);
  const double c0 = cpu_seconds();
  nlohmann::json settings;
  auto solver = sim::make_solver(m, c, settings);
  const path::PathSettings ps = sim::path_settings(c, m);
  const path::ForceCurve curve = path::trace_curve(*solver, m, ps);
  const double cpu = cpu_seconds() - c0;
  shooting::NewtonReport w;
  if (auto* sh = dynamic_cast<shooting::ShootingSolver*>(solver.get())) w = sh->work();
  double fmax = 0;
  for (const auto& p : curve.points) fmax = std::max(fmax, std::abs(p.obs.force));
  std::printf("%s %s: points %zu solves %d (failed %d) jac %d asm %d res %d rescued %d CPU %.3f s F_max %.6g N%s\n",
              argv[1], c.run.integrator.c_str(), curve.points.size(), curve.solves, curve.failed_solves, w.jacobians,
              w.stale_jacobians, w.residuals, w.accurate_rescues, cpu, fmax * m.scales.force(),
              curve.complete ? "" : (" stopped: " + curve.reason).c_str());
  if (argc > 3) {
    FILE* f = std::fopen(argv[3], "w");
    if (!f) return 1;
    for (const auto& p : curve.points)
      std::fprintf(f, "%.17g,%.17g\n", p.delta_c * m.scales.length, p.obs.force * m.scales.force());
    std::fclose(f);
  }
  return 0;
}
