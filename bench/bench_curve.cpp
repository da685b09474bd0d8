// Times full force-deformation curves. Prints Markdown tables.
//   build/bench/bench_curve [points] [repeats]
//     the issue-2 benchmark: Definity (Fig. 7) and PAH/PSS (Fig. 4), each segment integrator;
//   build/bench/bench_curve fem [case stem] [points] [repeats]
//     the issue-4 benchmark: one full curve of one case (default definity_fig7, its own [run]
//     points) with the shooting solver (CVODES and Odeint) and the FEM at 400 and 1600
//     elements, in one run on one machine; wall and CPU time of each;
//   build/bench/bench_curve solver [repeats] [default|variants] [case stem]
//     the issue-9 benchmark: Definity and PAH/PSS at 200 points, PLA R0 = 2 um, the different
//     wetting, an MF capsule and the table-tennis ball, each with both integrators in one run
//     (ratio CVODES / Odeint), with the Newton work (Jacobian passes, assembled Jacobians,
//     residual passes); `variants` adds the runs without Jacobian reuse and with the secant
//     predictor; a case stem runs that case alone;
//   build/bench/bench_curve derivatives [repeats]
//     the issue-9 item-7 benchmark: a curve with and without the parameter derivatives of two
//     keys (sim::simulate with SimulateOptions::derivatives), Definity (chi, kb) and PAH/PSS
//     (E, h) at 200 points, each integrator; the ratio of the two;
//   build/bench/bench_curve cases STEM [STEM ...]
//     the issue-3 benchmark: the named cases (e.g. tabletennis_fig6 mf_fig11_mercade) with
//     their own [run] settings (points, segments, tolerance, max_force), each with CVODES and
//     Odeint, one curve each; wall and CPU time, where the curve ended and why.
// Every solver is built by sim::make_solver, the same function `afmshell curve` uses (path
// settings as there too: points, max_force, [run] continuation, the wall homotopy's solvers), and
// only the path following (trace_curve) is timed: `afmshell curve` also solves the snapshot
// shapes and writes the files, which this leaves out.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/simulate.hpp"
#include "sim/solver_factory.hpp"
#include "io/case_file.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "shooting/multiple_shooting.hpp"
#include "cpu_time.hpp"

using namespace afm;

namespace {
model::Case load(const std::string& stem) {
  return io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
}


struct Timing {
  double wall = 1e300, cpu = 0;
  path::ForceCurve curve;
  int unknowns = 0;
  shooting::NewtonReport work; ///< of the case's own solver (not the wall homotopy's)
};

/// A change to the shooting solver's Newton settings and the path's predictor (algorithm
/// variants of the solver benchmark); the default changes nothing.
struct Variant {
  std::string label = "default";
  bool reuse_jacobian = true;
  bool tangent_predictor = true;
};

/// One full curve of case c (its [run] settings, with `points` if > 0), best of `repeats` by
/// wall time; the solver comes from sim::make_solver as in `afmshell curve`.
Timing time_curve(model::Case c, int points, int repeats, const Variant& v = {}) {
  if (points > 0) c.run.points = points;
  Timing t;
  for (int r = 0; r < repeats; ++r) {
    const model::Model m = model::make_model(c);
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    nlohmann::json settings;
    auto solver = sim::make_solver(m, c, settings);
    if (auto* sh = dynamic_cast<shooting::ShootingSolver*>(solver.get())) {
      shooting::NewtonSettings ns = sh->newton_settings();
      ns.reuse_jacobian = v.reuse_jacobian;
      sh->set_newton_settings(ns);
    }
    path::PathSettings ps = sim::path_settings(c, m); // as afmshell curve builds them
    ps.tangent_predictor = v.tangent_predictor;
    path::ForceCurve curve = path::trace_curve(*solver, m, ps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = cpu_seconds() - c0;
    if (auto* sh = dynamic_cast<shooting::ShootingSolver*>(solver.get())) t.work = sh->work();
    if (wall < t.wall) {
      t.wall = wall;
      t.cpu = cpu;
      t.curve = std::move(curve);
      t.unknowns = settings.value("unknowns", 0);
    }
  }
  return t;
}

double end_force(const path::ForceCurve& curve, const model::Model& m) {
  return curve.points.empty() ? 0.0 : curve.points.back().obs.force * m.scales.force();
}

double max_force(const path::ForceCurve& curve, const model::Model& m) {
  double f = 0;
  for (const auto& p : curve.points) f = std::max(f, p.obs.force * m.scales.force());
  return f;
}

/// "1.23 uN", "7.99 nN" ...
std::string si_force(double f) {
  char buf[32];
  if (f >= 1e-3) std::snprintf(buf, sizeof buf, "%.4g mN", f * 1e3);
  else if (f >= 1e-6) std::snprintf(buf, sizeof buf, "%.4g uN", f * 1e6);
  else std::snprintf(buf, sizeof buf, "%.4g nN", f * 1e9);
  return buf;
}

std::string si_length(double x) {
  char buf[32];
  if (x >= 1e-3) std::snprintf(buf, sizeof buf, "%.4g mm", x * 1e3);
  else if (x >= 1e-6) std::snprintf(buf, sizeof buf, "%.4g um", x * 1e6);
  else std::snprintf(buf, sizeof buf, "%.4g nm", x * 1e9);
  return buf;
}

/// One full curve per solver on one case, in this process: wall and CPU time (best of repeats
/// by wall time), solves, F at the end.
int bench_fem(const std::string& stem, int points, int repeats) {
  const model::Case c0 = load(stem);
  if (points <= 0) points = c0.run.points;
  const model::Model m = model::make_model(c0);
  const double R0 = c0.shell.radius;
  struct Run { std::string label; model::Case c; };
  std::vector<Run> runs;
  for (const char* integ : {"cvodes", "odeint"}) {
    model::Case c = c0;
    c.run.solver = model::SolverKind::Shooting;
    c.run.integrator = integ;
    runs.push_back({std::string("shooting, ") + integ, c});
  }
  for (int E : {400, 1600}) {
    model::Case c = c0;
    c.run.solver = model::SolverKind::Fem;
    c.run.segments = E;
    runs.push_back({"FEM, " + std::to_string(E) + " elements", c});
  }
  std::printf("%s, Delta_C to %.0f nm, %d target points, best of %d by wall time\n\n", stem.c_str(),
              c0.run.max_deformation * 1e9, points, repeats);
  std::printf("| solver | points | solves | wall [s] | CPU [s] | F at the end [nN] | buckling Delta_C [nm] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& r : runs) {
    const Timing t = time_curve(r.c, points, repeats);
    char bk[32] = "none";
    if (t.curve.buckling.found) std::snprintf(bk, sizeof bk, "%.2f", t.curve.buckling.delta_c * R0 * 1e9);
    std::printf("| %s | %zu | %d | %.2f | %.2f | %.6g%s | %s |\n", r.label.c_str(), t.curve.points.size(),
                t.curve.solves, t.wall, t.cpu, end_force(t.curve, m) * 1e9, t.curve.complete ? "" : " (stopped)", bk);
    std::fflush(stdout);
  }
  return 0;
}

/// The named cases with their own [run] settings, CVODES and Odeint, one curve each.
int bench_cases(const std::vector<std::string>& stems) {
  std::printf("| case | integrator | points | unknowns | solves (failed) | wall [s] | CPU [s] | Delta_C reached | "
              "F_max | buckling Delta_C | status |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& stem : stems) {
    const model::Case c0 = load(stem);
    const model::Model m = model::make_model(c0);
    for (const char* integ : {"cvodes", "odeint"}) {
      model::Case c = c0;
      c.run.integrator = integ;
      const Timing t = time_curve(c, 0, 1);
      const double L = m.scales.length;
      const double reached = t.curve.points.empty() ? 0.0 : t.curve.points.back().delta_c * L;
      const std::string bk = t.curve.buckling.found ? si_length(t.curve.buckling.delta_c * L) : "none";
      std::printf("| %s | %s | %zu | %d | %d (%d) | %.2f | %.2f | %s | %s | %s | %s |\n", stem.c_str(), integ,
                  t.curve.points.size(), t.unknowns, t.curve.solves, t.curve.failed_solves, t.wall, t.cpu,
                  si_length(reached).c_str(), si_force(max_force(t.curve, m)).c_str(), bk.c_str(),
                  t.curve.complete ? "complete" : ("stopped: " + t.curve.reason).c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
/// The solver benchmark (issue 9): each case with both integrators in one run, the default
/// algorithm and, with `variants`, modified Newton or the tangent predictor switched off.
int bench_solver(int repeats, bool variants, const std::string& only) {
  struct Item { const char* stem; int points; };
  const Item items[] = {{"definity_fig7", 200}, {"pahpss_fig4", 200}, {"pla_fig10_R2", 0},
                        {"teaching_wetting", 0}, {"mf_fig11_mercade", 0}, {"tabletennis_fig6", 0}};
  std::vector<Variant> vs{Variant{}};
  if (variants) {
    vs.push_back({"no Jacobian reuse", false, true});
    vs.push_back({"secant predictor", true, false});
  }
  std::printf("best of %d by wall time; CPU of that run; jac = Jacobian passes (forward sensitivities), "
              "asm = Jacobians assembled from kept propagators, res = residual passes (states only)\n\n", repeats);
  std::printf("| case | points | algorithm | integrator | solves (failed) | jac | asm | res | wall [s] | CPU [s] | "
              "cvodes / odeint | F at the end [nN] |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Item& it : items) {
    if (!only.empty() && only != it.stem) continue;
    const model::Case c0 = load(it.stem);
    const model::Model m = model::make_model(c0);
    for (const Variant& v : vs) {
      double wall[2] = {0, 0};
      int k = 0;
      for (const char* integ : {"cvodes", "odeint"}) {
        model::Case c = c0;
        c.run.integrator = integ;
        const Timing t = time_curve(c, it.points, repeats, v);
        wall[k] = t.wall;
        char ratio[32] = "";
        if (k == 1) std::snprintf(ratio, sizeof ratio, "%.2f", wall[0] / wall[1]);
        std::printf("| %s | %zu | %s | %s | %d (%d) | %d | %d | %d | %.3f | %.3f | %s | %.6g%s |\n", it.stem,
                    t.curve.points.size(), v.label.c_str(), integ, t.curve.solves, t.curve.failed_solves,
                    t.work.jacobians, t.work.stale_jacobians, t.work.residuals, t.wall, t.cpu, ratio,
                    end_force(t.curve, m) * 1e9, t.curve.complete ? "" : " (stopped)");
        std::fflush(stdout);
        ++k;
      }
    }
  }
  return 0;
}
} // namespace

/// sim::simulate with and without derivatives; best wall time of `repeats`.
int bench_derivatives(int repeats) {
  std::printf("| case | integrator | points | keys | curve [s] | curve + derivatives [s] | ratio |\n|---|---|---|---|---|---|---|\n");
  const std::pair<const char*, std::vector<std::string>> runs[] = {
      {"definity_fig7", {"area_dilatation_modulus", "bending_modulus"}}, {"pahpss_fig4", {"youngs_modulus", "thickness"}}};
  for (const auto& [stem, keys] : runs)
    for (const char* integ : {"cvodes", "odeint"}) {
      model::Case c = load(stem);
      c.run.integrator = integ;
      c.run.points = 200;
      double plain = 1e300, with = 1e300;
      std::size_t n = 0;
      for (int r = 0; r < repeats; ++r) {
        plain = std::min(plain, sim::simulate(c).seconds);
        sim::SimulateOptions o;
        o.derivatives = keys;
        const auto t0 = std::chrono::steady_clock::now();
        const sim::SimulatedCurve s = sim::simulate(c, o);
        with = std::min(with, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        n = s.delta_c_m.size();
        if (!s.derivative_error.empty()) std::printf("(derivatives failed: %s)\n", s.derivative_error.c_str());
      }
      std::printf("| %s | %s | %zu | %s, %s | %.2f | %.2f | %.2f |\n", stem, integ, n, keys[0].c_str(), keys[1].c_str(),
                  plain, with, with / plain);
      std::fflush(stdout);
    }
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "derivatives") return bench_derivatives(argc > 2 ? std::atoi(argv[2]) : 1);
  if (argc > 1 && std::string(argv[1]) == "solver")
    return bench_solver(argc > 2 ? std::atoi(argv[2]) : 1, argc > 3 && std::string(argv[3]) == "variants",
                        argc > 4 ? argv[4] : "");
  if (argc > 1 && std::string(argv[1]) == "fem")
    return bench_fem(argc > 2 ? argv[2] : "definity_fig7", argc > 3 ? std::atoi(argv[3]) : 0,
                     argc > 4 ? std::atoi(argv[4]) : 1);
  if (argc > 1 && std::string(argv[1]) == "cases") {
    std::vector<std::string> stems(argv + 2, argv + argc);
    if (stems.empty()) stems = {"tabletennis_fig6", "mf_fig11_mercade"};
    return bench_cases(stems);
  }
  const int points = argc > 1 ? std::atoi(argv[1]) : 200;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  std::printf("| case | integrator | points | unknowns | solves | best of %d [s] | CPU [s] | F at the end [nN] |\n",
              repeats);
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const char* stem : {"definity_fig7", "pahpss_fig4"}) {
    const model::Case c0 = load(stem);
    const model::Model m = model::make_model(c0);
    for (const char* integ : {"cvodes", "odeint"}) {
      model::Case c = c0;
      c.run.integrator = integ;
      const Timing t = time_curve(c, points, repeats);
      std::printf("| %s | %s | %zu | %d | %d | %.2f | %.2f | %.6g%s |\n", stem, integ, t.curve.points.size(),
                  t.unknowns, t.curve.solves, t.wall, t.cpu, end_force(t.curve, m) * 1e9,
                  t.curve.complete ? "" : " (stopped)");
      std::fflush(stdout);
    }
  }
}
