#pragma once
// The observable layer (issue 10 item 1): everything the project reports from one equilibrium,
// computed once from the solver-independent record observe::Meridian. Both equilibrium solvers
// implement EquilibriumSolver::observe() and profile() as these two functions of their record.
#include "model/model.hpp"
#include "observe/meridian.hpp"
#include "path/equilibrium_solver.hpp"

namespace afm::observe {

/// Forces (eqn (6) traction and the second evaluation), energies, volume, pole curvatures,
/// contact radius, ring contact and the smallest gap to each wall (FORMULATION.md section 7).
path::Observables observables(const Meridian& mr, const model::Model& m);

/// Shape, tensions and the disjoining pressures of eqn (5) on both walls, pole to pole (the
/// mirrored half unfolded).
path::Profile profile(const Meridian& mr, const model::Model& m);

/// Disjoining pressure of wall w (at position zw) at the shell point (r, z) with outward normal
/// (n_r, n_z), eqn (5): Pi = w'(delta) (grad delta . n).
double disjoining_pressure(const model::Wall& w, double zw, double r, double z, double n_r, double n_z);

} // namespace afm::observe
