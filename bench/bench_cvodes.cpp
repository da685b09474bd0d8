// The CVODES segment integrator's work on one case (issue 9): one full curve with the case's
// own [run] settings and the solver of `afmshell curve` (sim::make_solver), then the Newton work
// (Jacobian passes, assembled Jacobians, residual passes, solves rescued by the accurate mode)
// and the CPU time (STEM: a case of cases/, or a path ending in .toml); with a third argument the curve (Delta_C [m], F [N]) is written there ("-":
// not written). A fifth argument sets the passes in every solver of the curve, homotopy included:
// "segments" (one segment after the other), "batch" (residual passes batched,
// ShootingSettings::batch_segments), "batch-all" (Jacobian passes too, batch_sensitivities).
//   build/bench/bench_cvodes STEM [cvodes|odeint] [curve.csv|-] [points|0] [segments|batch|batch-all]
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
    std::fprintf(stderr, "usage: bench_cvodes STEM [cvodes|odeint] [curve.csv|-] [points|0] [segments|batch|batch-all]\n");
    return 2;
  }
  const std::string stem = argv[1];
  model::Case c = io::read_case(stem.ends_with(".toml") ? stem : std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
  if (argc > 2) c.run.integrator = argv[2];
  if (argc > 4 && std::stoi(argv[4]) > 0) c.run.points = std::stoi(argv[4]);
  const model::Model m = model::make_model(c);
  const double c0 = cpu_seconds();
  nlohmann::json settings;
  auto solver = sim::make_solver(m, c, settings);
  path::PathSettings ps = sim::path_settings(c, m);
  const std::string pass = argc > 5 ? argv[5] : "";
  if (pass == "batch" || pass == "batch-all" || pass == "segments") {
    const auto set_pass = [states = pass != "segments", sens = pass == "batch-all"](path::EquilibriumSolver& s) {
      if (auto* sh = dynamic_cast<shooting::ShootingSolver*>(&s)) sh->set_batch_segments(states, sens);
    };
    set_pass(*solver);
    ps.solver_for = [inner = ps.solver_for, set_pass](const model::Model& mm) {
      auto s = inner(mm);
      if (s) set_pass(*s);
      return s;
    };
  } else if (!pass.empty()) {
    std::fprintf(stderr, "bench_cvodes: the fifth argument is segments, batch or batch-all, not \"%s\"\n", pass.c_str());
    return 2;
  }
  const path::ForceCurve curve = path::trace_curve(*solver, m, ps);
  const double cpu = cpu_seconds() - c0;
  shooting::NewtonReport w;
  if (auto* sh = dynamic_cast<shooting::ShootingSolver*>(solver.get())) w = sh->work();
  double fmax = 0;
  for (const auto& p : curve.points) fmax = std::max(fmax, std::abs(p.obs.force));
  std::printf("%s %s%s: points %zu solves %d (failed %d) jac %d asm %d res %d rescued %d CPU %.3f s F_max %.6g N buckling %.12g m%s\n",
              argv[1], c.run.integrator.c_str(), pass.empty() ? "" : (" " + pass).c_str(), curve.points.size(), curve.solves, curve.failed_solves, w.jacobians,
              w.stale_jacobians, w.residuals, w.accurate_rescues, cpu, fmax * m.scales.force(),
              curve.buckling.found ? curve.buckling.delta_c * m.scales.length : 0.0, curve.complete ? "" : (" stopped: " + curve.reason).c_str());
  if (argc > 3 && std::string(argv[3]) != "-") {
    FILE* f = std::fopen(argv[3], "w");
    if (!f) return 1;
    for (const auto& p : curve.points)
      std::fprintf(f, "%.17g,%.17g\n", p.delta_c * m.scales.length, p.obs.force * m.scales.force());
    std::fclose(f);
  }
  return 0;
}
