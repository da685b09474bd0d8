// The solver a case asks for (shared by the commands, the fit and the sweeps).
#include "sim/solver_factory.hpp"

#include "fem/fem_solver.hpp"
#include "shooting/multiple_shooting.hpp"

namespace afm::sim {

std::unique_ptr<path::EquilibriumSolver> make_solver(const model::Model& m, const model::Case& c,
                                                     nlohmann::json& settings, bool pole_to_pole) {
  if (c.run.solver == model::SolverKind::Fem) {
    // The B-spline FEM: [run] segments (or --segments / --elements) is its element count,
    // 0 = the default 400; the grading follows kb^, deltaA^ and the curve's reach.
    fem::FemSettings s;
    if (c.run.segments > 0) s.elements = c.run.segments;
    s.max_pole_deformation = 0.5 * c.run.max_deformation / c.shell.radius;
    auto solver = std::make_unique<fem::FemSolver>(m, s);
    settings = {{"elements", solver->elements()}, {"gauss_points", s.gauss_points},
                {"unknowns", solver->n_unknowns()}, {"residual_tol", s.residual_tol},
                {"step_tol", s.step_tol}, {"graded", s.graded}};
    return solver;
  }
  shooting::ShootingSettings s;
  s.rtol = c.run.tolerance;
  s.segments = c.run.segments;
  s.integrator = c.run.integrator;
  s.max_pole_deformation = 0.5 * c.run.max_deformation / c.shell.radius;
  s.force_pole_to_pole = pole_to_pole;
  auto solver = std::make_unique<shooting::ShootingSolver>(m, s);
  settings = {{"integrator", s.integrator}, {"rtol", s.rtol}, {"pole_start_s0", s.eps},
              {"segments", solver->nodes().size() - 1}, {"unknowns", solver->n_unknowns()},
              {"newton_fnormtol", solver->newton_settings().fnormtol},
              {"newton_accept_residual", solver->newton_settings().accept_factor * solver->newton_settings().fnormtol},
              // CVODES integrates the residual passes tighter than the Jacobian passes; Odeint at rtol
              {"residual_pass_rtol", s.integrator == "cvodes" ? s.rtol * s.residual_tolerance_ratio : s.rtol},
              {"newton_reuse_jacobian", solver->newton_settings().reuse_jacobian}};
  return solver;
}

std::unique_ptr<path::EquilibriumSolver> make_solver_like(const model::Model& m, const model::Case& c,
                                                          const path::EquilibriumSolver& layout) {
  if (const auto* fem = dynamic_cast<const fem::FemSolver*>(&layout)) {
    fem::FemSettings s;
    s.breaks = fem->breaks();
    return std::make_unique<fem::FemSolver>(m, s);
  }
  const auto* shoot = dynamic_cast<const shooting::ShootingSolver*>(&layout);
  if (!shoot) throw std::invalid_argument("make_solver_like: unknown solver " + layout.name());
  if (!shoot->pole_to_pole() && !m.symmetric())
    throw std::invalid_argument("the walls differ in the perturbed model, but the curve was solved on the symmetric "
                                "half shell: trace it pole to pole");
  shooting::ShootingSettings s;
  s.rtol = c.run.tolerance;
  s.integrator = c.run.integrator;
  s.nodes = shoot->nodes();
  s.force_pole_to_pole = shoot->pole_to_pole();
  s.newton = shoot->newton_settings();
  return std::make_unique<shooting::ShootingSolver>(m, s);
}

path::PathSettings path_settings(const model::Case& c, const model::Model& m) {
  path::PathSettings ps;
  ps.max_deformation = c.run.max_deformation / m.scales.length;
  if (c.run.max_force) ps.max_force = *c.run.max_force / m.scales.force();
  ps.points = c.run.points;
  ps.continuation = c.run.continuation == model::ContinuationKind::Arclength ? path::Continuation::Arclength
                                                                             : path::Continuation::Natural;
  ps.solver_for = homotopy_solvers(c);
  ps.budget.max_solves = c.run.max_solves;
  ps.budget.time_limit = c.run.time_limit;
  ps.budget.solve_time_limit = c.run.solve_time_limit;
  return ps;
}

path::SolverFactory homotopy_solvers(const model::Case& c) {
  return [c](const model::Model& m) {
    nlohmann::json ignored;
    return make_solver(m, c, ignored, true);
  };
}

} // namespace afm::sim
