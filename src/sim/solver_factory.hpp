#pragma once
// Builds the equilibrium solver a case asks for ([run] solver, segments/elements, tolerance,
// integrator); shared by `afmshell curve` and `afmshell crosscheck`.
#include <memory>
#include <nlohmann/json.hpp>
#include "model/case.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "path/equilibrium_solver.hpp"
#include "path/wall_homotopy.hpp"

namespace afm::sim {

/// The solver for c.run.solver; `settings` receives its numerical settings (for metadata.json),
/// including "unknowns". `pole_to_pole` makes the shooting solver skip the half-shell form even
/// for symmetric walls (the FEM is always pole to pole).
std::unique_ptr<path::EquilibriumSolver> make_solver(const model::Model& m, const model::Case& c,
                                                     nlohmann::json& settings, bool pole_to_pole = false);

/// A solver of the same kind and settings as `layout`, on model `m` (a perturbed parameter),
/// with exactly `layout`'s unknowns: the shooting nodes and arrangement, the FEM breakpoints.
/// Throws std::invalid_argument when `m` cannot be solved with that layout (a symmetric
/// half-shell layout for a model whose walls differ).
std::unique_ptr<path::EquilibriumSolver> make_solver_like(const model::Model& m, const model::Case& c,
                                                          const path::EquilibriumSolver& layout);

/// The path following a case's [run] asks for: max_deformation, max_force, points,
/// continuation and the budget (max_solves, time_limit) in the model's units, and the wall
/// homotopy's solvers; no callbacks, no cancellation flag.
path::PathSettings path_settings(const model::Case& c, const model::Model& m);

/// Solvers for the wall homotopy's blended models (path/wall_homotopy.hpp), with the case's
/// settings and the unknowns' layout of the case's own solver.
path::SolverFactory homotopy_solvers(const model::Case& c);

} // namespace afm::sim
