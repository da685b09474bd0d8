// Where one sweep point's time goes (issue 14 items 2 and the 30 x 30 map, docs/sweeps.md):
// the approach (from the sphere to the zero-force point) against the contact branch, in CPU
// time of the thread, for Definity (cases/definity_fig7.toml) at chosen (kb_hat, PA_hat).
//   build/bench/bench_sweep_point INTEGRATOR CONTINUATION POINTS REACH [stop] [warm] [kb:PA ...]
// stop: end each curve at the buckling event (sim::SimulateOptions::stop_at_buckling).
// warm: each point from the previous point's zero-force state (sim::SimulateOptions::warm_start).
// REACH: a length ("500nm") or "eqn15xF" (F times eqn (15)'s Delta_C = 15 sqrt(kb^) R0, nu = 0.5).
// Prints one Markdown row per point: approach CPU, branch CPU, solves, where it ended, buckling,
// regime (sim::classify_regime).
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/case_file.hpp"
#include "io/units.hpp"
#include "model/asymptotes.hpp"
#include "sim/simulate.hpp"
#include "sim/sweep_groups.hpp"
#include "sim/sweep_regime.hpp"

using namespace afm;

namespace {
double thread_cpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
} // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s cvodes|odeint natural|arclength POINTS REACH [kb:PA ...]\n", argv[0]);
    return 2;
  }
  const std::string integrator = argv[1], continuation = argv[2], reach = argv[4];
  const int points = std::atoi(argv[3]);
  std::vector<std::pair<double, double>> grid;
  bool stop = false, warm = false;
  for (int i = 5; i < argc; ++i) {
    if (std::string(argv[i]) == "stop") stop = true;
    if (std::string(argv[i]) == "warm") warm = true;
    double kb = 0, pa = 0;
    if (std::sscanf(argv[i], "%lf:%lf", &kb, &pa) == 2) grid.emplace_back(kb, pa);
  }
  if (grid.empty()) grid = {{3e-6, 1e-3}, {5.5e-5, 1e-3}, {5.5e-5, 0.41}, {1e-3, 3}, {1.3e-5, 3}};
  std::printf("| kb^ | PA^ | reach nm | approach CPU s | branch CPU s | solves (approach) | points | ended | buckling nm | regime |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n");
  sim::WarmStart previous;
  for (auto [kb, pa] : grid) {
    model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
    c.run.integrator = integrator;
    c.run.continuation = continuation == "arclength" ? model::ContinuationKind::Arclength
                                                     : model::ContinuationKind::Natural;
    c.run.points = points;
    sim::set_group(c, "kb_hat", kb);
    sim::set_group(c, "PA_hat", pa);
    const double R0 = c.shell.radius;
    if (reach.rfind("eqn15x", 0) == 0) c.run.max_deformation = std::atof(reach.c_str() + 6) * 15 * std::sqrt(kb) * R0;
    else c.run.max_deformation = io::parse_quantity(reach, io::Dimension::Length, "REACH");
    double t_start = thread_cpu(), t_contact = -1;
    int solves = 0, approach_solves = 0;
    sim::SimulateOptions o;
    o.stop_at_buckling = stop;
    if (warm) o.warm_start = &previous;
    o.progress = [&](double) {
      if (t_contact < 0) t_contact = thread_cpu(), approach_solves = solves;
    };
    const bool verbose = std::getenv("BENCH_LOG") != nullptr;
    o.log = [&](const std::string& line) {
      solves += line.rfind("solve", 0) == 0;
      if (verbose) std::fprintf(stderr, "%8.3f %s\n", thread_cpu() - t_start, line.c_str());
    };
    const sim::SimulatedCurve s = sim::simulate(c, o);
    const double t_end = thread_cpu();
    previous = s.zero_force_state();
    if (t_contact < 0) t_contact = t_end;
    const sim::Regime r = sim::classify_regime(s.delta_c_m, s.force_N, s.buckling_delta_c_m, s.model);
    std::printf("| %.3g | %.3g%s | %.0f | %.3f | %.3f | %d (%d) | %zu | %s | %s | %s |\n", kb, pa, s.warm_started ? " (warm)" : "", c.run.max_deformation * 1e9,
                t_contact - t_start, t_end - t_contact, s.curve.solves, approach_solves, s.delta_c_m.size(),
                s.complete ? "complete" : s.reason.substr(0, 50).c_str(),
                s.buckling_delta_c_m ? std::to_string(static_cast<int>(*s.buckling_delta_c_m * 1e9)).c_str() : "-",
                r.sequence.c_str());
    std::fflush(stdout);
  }
}
