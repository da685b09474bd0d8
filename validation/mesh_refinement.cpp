// Mesh-refinement study of the B-spline FEM (issue 4, item 6): the force at FIXED Delta_C values
// for 400, 800, 1600 and 3200 elements, on one lipid case (cases/lipid_abousaleh_fig9.toml) and
// one polymer case (cases/pahpss_fig4.toml), with the multiple-shooting solver at a tight
// tolerance (Boost.Odeint, rtol 1e-12) as reference. Prints Markdown tables for docs/validation.md.
//
// Each mesh traces its own curve (its own zero-force point, eqn 7) and is then solved exactly at
// z_cs = z_cs(F = 0) - Delta_C (analysis::solve_at_delta_c), so F is compared at the same
// Delta_C, not at different path points. The element grading is the automatic one, fixed by the
// case (kb^, deltaA^, the curve's reach), so the meshes differ only in the element count.
// Successive differences e_N = |F_N - F_2N| and the observed order log2(e_N / e_2N). Also F at
// a fixed cantilever position (the shooting reference's z_cs(F = 0) - Delta_C on every mesh):
// free of each mesh's zero-force point, whose ~1e-10 R0 uncertainty is what limits the
// fixed-Delta_C differences of the stiff polymer case beyond 800 elements.
//   build/validation/mesh_refinement [points] [elements...]
//   (defaults: 30 points; 100 200 400 800 1600 3200 elements: the coarse meshes show the
//   asymptotic order where 400 and up are already at the solver's resolution)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "analysis/curve_compare.hpp"
#include "fem/fem_solver.hpp"
#include "io/case_file.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "shooting/multiple_shooting.hpp"

using namespace afm;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Study {
  std::string stem;
  std::vector<double> delta_c; ///< [m]
};

struct Column {
  std::string label;
  std::vector<double> F;  ///< [N] at fixed Delta_C, NaN where the solve failed
  std::vector<double> Fz; ///< [N] at fixed z_cs = the shooting reference's z_cs(F=0) - Delta_C
  double z_cs_zero = 0, seconds = 0;
  int unknowns = 0;
  std::string failure; ///< why the curve stopped, when it did
};

/// F at each Delta_C (own zero-force point); with zref, also F at the fixed cantilever position
/// zref - Delta_C^ (the reference's zero-force point for every mesh) into Fz.
std::vector<double> sample(path::EquilibriumSolver& solver, const path::ForceCurve& curve, const model::Model& m,
                           const std::vector<double>& dcs, const std::string& label, double zref = NAN,
                           std::vector<double>* Fz = nullptr) {
  std::vector<double> F;
  for (double dc : dcs) {
    const auto ex = analysis::solve_at_delta_c(solver, curve, dc / m.scales.length);
    if (!ex.ok) std::fprintf(stderr, "%s: no exact solve at Delta_C = %g m: %s\n", label.c_str(), dc, ex.how.c_str());
    F.push_back(ex.ok ? ex.obs.force * m.scales.force() : NAN);
    if (!Fz) continue;
    Eigen::VectorXd u = ex.u;
    const bool ok = ex.ok && solver.solve({path::ControlKind::CantileverPosition, zref - dc / m.scales.length}, u).ok;
    Fz->push_back(ok ? solver.observe(u).force * m.scales.force() : NAN);
  }
  return F;
}

void run(const Study& st, int points, const std::vector<int>& meshes) {
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/" + st.stem + ".toml");
  c.run.max_deformation = st.delta_c.back();
  const model::Model m = model::make_model(c);
  const double R0 = c.shell.radius;
  path::PathSettings ps;
  ps.max_deformation = c.run.max_deformation / R0;
  ps.points = points;

  // reference: shooting, odeint at rtol 1e-12
  Column ref;
  {
    shooting::ShootingSettings s;
    s.rtol = 1e-12;
    s.integrator = "odeint";
    s.max_pole_deformation = 0.5 * c.run.max_deformation / R0;
    const auto t0 = std::chrono::steady_clock::now();
    shooting::ShootingSolver solver(m, s);
    const auto curve = path::trace_curve(solver, m, ps);
    if (!curve.complete) std::fprintf(stderr, "shooting curve stopped: %s\n", curve.reason.c_str());
    ref.F = sample(solver, curve, m, st.delta_c, "shooting");
    ref.seconds = seconds_since(t0);
    ref.z_cs_zero = curve.z_cs_zero;
    ref.unknowns = solver.n_unknowns();
    ref.label = "shooting (odeint, rtol 1e-12)";
  }
  std::vector<Column> cols;
  for (int E : meshes) {
    fem::FemSettings s;
    s.elements = E;
    s.max_pole_deformation = 0.5 * c.run.max_deformation / R0;
    const auto t0 = std::chrono::steady_clock::now();
    fem::FemSolver solver(m, s);
    const auto curve = path::trace_curve(solver, m, ps);
    if (!curve.complete) std::fprintf(stderr, "FEM %d: curve stopped: %s\n", E, curve.reason.c_str());
    Column col;
    col.label = std::to_string(E);
    col.F = sample(solver, curve, m, st.delta_c, "FEM " + col.label, ref.z_cs_zero, &col.Fz);
    col.seconds = seconds_since(t0);
    col.z_cs_zero = curve.z_cs_zero;
    col.unknowns = solver.n_unknowns();
    if (!curve.complete) col.failure = curve.reason;
    cols.push_back(col);
    std::fprintf(stderr, "  %s: %d elements done in %.1f s\n", st.stem.c_str(), E, col.seconds);
  }

  std::printf("\n### %s (`cases/%s.toml`), curves of %d points to Delta_C = %.0f nm\n\n", st.stem.c_str(),
              st.stem.c_str(), points, c.run.max_deformation * 1e9);
  std::printf("| elements | unknowns | z_cs(F=0) - shooting's [R0] | time [s] |\n|---|---|---|---|\n");
  for (const auto& col : cols) {
    if (col.failure.empty())
      std::printf("| %s | %d | %+.2e | %.1f |\n", col.label.c_str(), col.unknowns, col.z_cs_zero - ref.z_cs_zero,
                  col.seconds);
    else
      std::printf("| %s | %d | curve stopped: %s | %.1f |\n", col.label.c_str(), col.unknowns, col.failure.c_str(),
                  col.seconds);
  }
  std::printf("| %s | %d | 0 | %.1f |\n\n", ref.label.c_str(), ref.unknowns, ref.seconds);
  for (size_t k = 0; k < st.delta_c.size(); ++k) {
    std::printf("Delta_C = %.0f nm, shooting F = %.10g nN\n\n", st.delta_c[k] * 1e9, ref.F[k] * 1e9);
    std::printf("| elements | F [nN] | e_N = abs(F_N - F_2N) / F | observed order log2(e_N / e_2N) | F / F_shooting - 1 "
                "| at fixed z_cs: e_N | order |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    std::vector<double> e, ez;
    for (size_t i = 0; i + 1 < cols.size(); ++i) {
      e.push_back(std::abs(cols[i].F[k] - cols[i + 1].F[k]) / std::abs(ref.F[k]));
      ez.push_back(std::abs(cols[i].Fz[k] - cols[i + 1].Fz[k]) / std::abs(ref.F[k]));
    }
    for (size_t i = 0; i < cols.size(); ++i) {
      char es[32] = "", os[32] = "", ezs[32] = "", ozs[32] = "";
      if (i < ez.size() && std::isfinite(ez[i])) std::snprintf(ezs, sizeof ezs, "%.2e", ez[i]);
      if (i + 1 < ez.size() && std::isfinite(ez[i]) && std::isfinite(ez[i + 1]) && ez[i + 1] > 0)
        std::snprintf(ozs, sizeof ozs, "%.2f", std::log2(ez[i] / ez[i + 1]));
      if (i < e.size() && std::isfinite(e[i])) std::snprintf(es, sizeof es, "%.2e", e[i]);
      if (i + 1 < e.size() && std::isfinite(e[i]) && std::isfinite(e[i + 1]) && e[i + 1] > 0)
        std::snprintf(os, sizeof os, "%.2f", std::log2(e[i] / e[i + 1]));
      if (!std::isfinite(cols[i].F[k])) {
        std::printf("| %s | no solution | | | | | |\n", cols[i].label.c_str());
        continue;
      }
      std::printf("| %s | %.12g | %s | %s | %+.2e | %s | %s |\n", cols[i].label.c_str(), cols[i].F[k] * 1e9, es, os,
                  cols[i].F[k] / ref.F[k] - 1.0, ezs, ozs);
    }
    std::printf("\n");
  }
  std::fflush(stdout);
}
} // namespace

int main(int argc, char** argv) {
  const int points = argc > 1 ? std::atoi(argv[1]) : 30;
  std::vector<int> meshes;
  for (int i = 2; i < argc; ++i) meshes.push_back(std::atoi(argv[i]));
  if (meshes.empty()) meshes = {100, 200, 400, 800, 1600, 3200};
  run({"lipid_abousaleh_fig9", {140e-9, 700e-9, 1400e-9}}, points, meshes);
  run({"pahpss_fig4", {40e-9, 150e-9, 300e-9}}, points, meshes);
}
