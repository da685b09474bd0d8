// The B-spline FEM against the multiple-shooting solver on the same case, and its mesh
// convergence (issue 4). Definity (cases/definity_fig7.toml): Mooney-Rivlin, gas, 4-2 potential.
#include <gtest/gtest.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include "io/case_file.hpp"
#include "problems/cases.hpp"
#include "problems/run_curve.hpp"
#include "problems/run_fem_curve.hpp"

using namespace afm;

namespace {
using testcases::definity;
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

TEST(FemCurve, AgreesWithShootingOnDefinity) {
  // Each solver's own curve (own zero-force point), each solved at exactly Delta_C = 100 and
  // 200 nm: the forces must agree to 0.5 % of the largest force.
  const model::Case c = definity(200e-9);
  const double R0 = c.shell.radius;
  auto t0 = std::chrono::steady_clock::now();
  auto shoot = testcases::trace(c, 20);
  const double t_shoot = seconds_since(t0);
  ASSERT_TRUE(shoot->curve.complete) << shoot->curve.reason;
  t0 = std::chrono::steady_clock::now();
  auto fem = testcases::trace_fem(c, 20, 400);
  const double t_fem = seconds_since(t0);
  ASSERT_TRUE(fem->curve.complete) << fem->curve.reason;
  std::printf("20-point curves to 200 nm: shooting %.2f s, FEM (400 elements) %.2f s\n", t_shoot, t_fem);
  std::printf("z_cs(F = 0): shooting %.9f, FEM %.9f (difference %.2e R0)\n", shoot->curve.z_cs_zero,
              fem->curve.z_cs_zero, fem->curve.z_cs_zero - shoot->curve.z_cs_zero);
  double fmax = 0;
  for (const auto& p : shoot->curve.points) fmax = std::max(fmax, std::abs(p.obs.force));
  for (double dc : {100e-9, 200e-9}) {
    const auto os = testcases::solve_at_deformation(*shoot->solver, shoot->curve, dc / R0);
    const auto of = testcases::solve_at_deformation(*fem->solver, fem->curve, dc / R0);
    ASSERT_TRUE(os && of);
    const double rel = (of->force - os->force) / fmax;
    std::printf("Delta_C = %.0f nm: F_shoot = %.8e, F_fem = %.8e, (F_fem - F_shoot)/F_max = %.2e; "
                "FEM F_sub/F - 1 = %.1e; W_total shoot %.8e fem %.8e; V shoot %.10f fem %.10f\n",
                dc * 1e9, os->force, of->force, rel, of->force_equator / of->force - 1.0, os->total_energy(),
                of->total_energy(), os->volume, of->volume);
    EXPECT_LT(std::abs(rel), 5e-3);
    EXPECT_LT(std::abs(of->force_equator / of->force - 1.0), 1e-6);
  }
  // The 3e-6 above is the shooting solver's own error at its default tolerance (rtol 1e-8
  // moves its zero-force point by ~5e-8 R0): against shooting at rtol 1e-12 (odeint) the two
  // discretisations agree to a few 1e-10 (the FEM's mesh error at 400 elements is ~4e-9).
  auto fine = testcases::trace(c, 20, 1e-12, 0, "odeint");
  ASSERT_TRUE(fine->curve.complete) << fine->curve.reason;
  for (double dc : {100e-9, 200e-9}) {
    const auto os = testcases::solve_at_deformation(*fine->solver, fine->curve, dc / R0);
    const auto of = testcases::solve_at_deformation(*fem->solver, fem->curve, dc / R0);
    ASSERT_TRUE(os && of);
    const double rel = of->force / os->force - 1.0;
    const double relU = (of->total_energy() - os->total_energy()) / std::abs(os->W_int);
    std::printf("Delta_C = %.0f nm vs shooting at rtol 1e-12: F_fem / F_shoot - 1 = %.2e, dU_T / |W_int| = %.2e, "
                "z_cs(F = 0) difference %.2e R0\n", dc * 1e9, rel, relU, fem->curve.z_cs_zero - fine->curve.z_cs_zero);
    EXPECT_LT(std::abs(rel), 1e-7);
    EXPECT_LT(std::abs(relU), 1e-7);
  }
}

TEST(FemCurve, MeshRefinementConverges) {
  // F and U_T at a fixed cantilever position (Delta_C = 200 nm on the 800-element curve) for
  // 100, 200, 400, 800 elements (and 1600 as reference), each solved from the 800-element
  // shape carried over to its mesh. Observed order from successive differences.
  const model::Case c = definity(200e-9);
  const double R0 = c.shell.radius;
  auto fine = testcases::trace_fem(c, 12, 800);
  ASSERT_TRUE(fine->curve.complete) << fine->curve.reason;
  Eigen::VectorXd u_fine;
  ASSERT_TRUE(testcases::solve_at_deformation(*fine->solver, fine->curve, 200e-9 / R0, &u_fine));
  const double zcs = u_fine(fine->solver->index_zcs());
  const path::Control ctl{path::ControlKind::CantileverPosition, zcs};
  std::vector<int> meshes{100, 200, 400, 800, 1600};
  std::vector<double> F, U;
  for (int E : meshes) {
    fem::FemSettings s;
    s.elements = E;
    s.max_pole_deformation = 0.5 * c.run.max_deformation / R0;
    fem::FemSolver solver(fine->model, s);
    Eigen::VectorXd u = solver.transfer(*fine->solver, u_fine);
    const auto t0 = std::chrono::steady_clock::now();
    const auto sum = solver.solve(ctl, u);
    ASSERT_TRUE(sum.ok) << E << " elements: " << sum.message;
    const auto o = solver.observe(u);
    F.push_back(o.force);
    U.push_back(o.total_energy());
    std::printf("%5d elements: F = %.12e, U_T = %.12e (%d Newton iterations, %.2f s)\n", E, o.force,
                o.total_energy(), sum.iterations, seconds_since(t0));
  }
  for (size_t k = 0; k + 2 < meshes.size(); ++k) {
    const double eF0 = std::abs(F[k] - F[k + 1]), eF1 = std::abs(F[k + 1] - F[k + 2]);
    const double eU0 = std::abs(U[k] - U[k + 1]), eU1 = std::abs(U[k + 1] - U[k + 2]);
    const double pF = std::log2(eF0 / eF1), pU = std::log2(eU0 / eU1);
    std::printf("%d/%d/%d: |dF| %.2e -> %.2e, order %.2f; |dU| %.2e -> %.2e, order %.2f\n", meshes[k],
                meshes[k + 1], meshes[k + 2], eF0, eF1, pF, eU0, eU1, pU);
    // at the finest level the differences reach the solver's resolution: judge the coarse pairs
    if (k + 3 < meshes.size()) EXPECT_GT(pF, 1.5);
  }
  // the 400-element mesh (the default) is within 1e-4 of the finest
  EXPECT_LT(std::abs(F[2] / F[4] - 1.0), 1e-4);
}
