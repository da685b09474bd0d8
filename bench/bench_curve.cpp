// Times full force-deformation curves. Prints Markdown tables.
//   build/bench/bench_curve [points] [repeats]
//     the issue-2 benchmark: Definity (Fig. 7) and PAH/PSS (Fig. 4), each segment integrator;
//   build/bench/bench_curve fem [case stem] [points] [repeats]
//     the issue-4 benchmark: one full curve of one case (default definity_fig7, its own [run]
//     points) with the shooting solver (CVODES and Odeint) and the FEM at 400 and 1600
//     elements, in one run on one machine; wall and CPU time of each.
#include <sys/resource.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/case_file.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "fem/fem_solver.hpp"
#include "shooting/multiple_shooting.hpp"

using namespace afm;

namespace {
struct Timing { double best = 1e300; path::ForceCurve curve; int unknowns = 0; };

Timing time_curve(const model::Case& c, const std::string& integrator, int points, int repeats) {
  Timing t;
  for (int r = 0; r < repeats; ++r) {
    const model::Model m = model::make_model(c);
    shooting::ShootingSettings s;
    s.rtol = c.run.tolerance;
    s.integrator = integrator;
    s.max_pole_deformation = 0.5 * c.run.max_deformation / c.shell.radius;
    const auto t0 = std::chrono::steady_clock::now();
    shooting::ShootingSolver solver(m, s);
    path::PathSettings ps;
    ps.max_deformation = c.run.max_deformation / c.shell.radius;
    ps.points = points;
    path::ForceCurve curve = path::trace_curve(solver, m, ps);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (secs < t.best) { t.best = secs; t.curve = std::move(curve); t.unknowns = solver.n_unknowns(); }
  }
  return t;
}
} // namespace

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// One full curve per solver on one case, in this process: wall and CPU time (best of repeats
/// by wall time), solves, F at the end.
int bench_fem(const std::string& stem, int points, int repeats) {
  const model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
  if (points <= 0) points = c.run.points;
  const model::Model m = model::make_model(c);
  const double R0 = c.shell.radius;
  struct Run { std::string label; std::function<std::unique_ptr<path::EquilibriumSolver>()> make; };
  std::vector<Run> runs;
  for (const char* integ : {"cvodes", "odeint"})
    runs.push_back({std::string("shooting, ") + integ, [&c, &m, R0, integ]() -> std::unique_ptr<path::EquilibriumSolver> {
                      shooting::ShootingSettings s;
                      s.rtol = c.run.tolerance;
                      s.integrator = integ;
                      s.max_pole_deformation = 0.5 * c.run.max_deformation / R0;
                      return std::make_unique<shooting::ShootingSolver>(m, s);
                    }});
  for (int E : {400, 1600})
    runs.push_back({"FEM, " + std::to_string(E) + " elements", [&c, &m, R0, E]() -> std::unique_ptr<path::EquilibriumSolver> {
                      fem::FemSettings s;
                      s.elements = E;
                      s.max_pole_deformation = 0.5 * c.run.max_deformation / R0;
                      return std::make_unique<fem::FemSolver>(m, s);
                    }});
  std::printf("%s, Delta_C to %.0f nm, %d target points, best of %d by wall time\n\n", stem.c_str(),
              c.run.max_deformation * 1e9, points, repeats);
  std::printf("| solver | points | solves | wall [s] | CPU [s] | F at the end [nN] | buckling Delta_C [nm] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& r : runs) {
    double best_wall = 1e300, best_cpu = 0;
    path::ForceCurve best;
    for (int k = 0; k < repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_seconds();
      auto solver = r.make();
      path::PathSettings ps;
      ps.max_deformation = c.run.max_deformation / R0;
      ps.points = points;
      path::ForceCurve curve = path::trace_curve(*solver, m, ps);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = cpu_seconds() - c0;
      if (wall < best_wall) { best_wall = wall; best_cpu = cpu; best = std::move(curve); }
    }
    const double F = best.points.empty() ? 0.0 : best.points.back().obs.force * m.scales.force();
    char bk[32] = "none";
    if (best.buckling.found) std::snprintf(bk, sizeof bk, "%.2f", best.buckling.delta_c * R0 * 1e9);
    std::printf("| %s | %zu | %d | %.2f | %.2f | %.6g%s | %s |\n", r.label.c_str(), best.points.size(), best.solves,
                best_wall, best_cpu, F * 1e9, best.complete ? "" : " (stopped)", bk);
    std::fflush(stdout);
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "fem")
    return bench_fem(argc > 2 ? argv[2] : "definity_fig7", argc > 3 ? std::atoi(argv[3]) : 0,
                     argc > 4 ? std::atoi(argv[4]) : 1);
  const int points = argc > 1 ? std::atoi(argv[1]) : 200;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  std::printf("| case | integrator | points | unknowns | solves | best of %d [s] | F at the end [nN] |\n", repeats);
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const char* stem : {"definity_fig7", "pahpss_fig4"}) {
    const model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
    for (const char* integ : {"cvodes", "odeint"}) {
      const Timing t = time_curve(c, integ, points, repeats);
      const model::Model m = model::make_model(c);
      const double F = t.curve.points.empty() ? 0.0 : t.curve.points.back().obs.force * m.scales.force();
      std::printf("| %s | %s | %zu | %d | %d | %.2f | %.6g%s |\n", stem, integ, t.curve.points.size(), t.unknowns,
                  t.curve.solves, t.best, F * 1e9, t.curve.complete ? "" : " (stopped)");
      std::fflush(stdout);
    }
  }
}
