#pragma once
// Whether an FEM mesh resolves the lengths the dimensionless groups set near the poles, where
// the walls touch: the bending length lB = kb^(1/4) R0 and, for the attractive-repulsive
// potential, the film's lateral reach sqrt(2 deltaA^) R0. Measured on the cases of
// docs/robustness.md: below 0.75 pole elements per length the force is off by 2% to 200%
// (refused); from 0.75 to 1.5 by 0.07% to 0.7% (a warning); above 2 by less than 0.01%.
#include <string>
#include "model/model.hpp"
#include "path/equilibrium_solver.hpp"

namespace afm::app {

/// Nothing for a shooting solver or a fine mesh; a warning line for a marginal one. Throws
/// std::invalid_argument naming `option` (e.g. "--elements 4") for a mesh too coarse.
std::string check_fem_mesh(const path::EquilibriumSolver& solver, const model::Model& m, const std::string& option);

} // namespace afm::app
