#pragma once
// Getting onto the contact branch when the two walls differ (a spherical or general tip,
// different wetting): continuation in the walls themselves.
//
// With different walls the approach from equal films follows the bridge stretched between
// the two films, an equilibrium unstable to vertical translation that ends on a shell hanging
// from the cantilever (the PLA capsules of Fig. 10), and a start with the south pole in the
// substrate's film is too far from the sphere for Newton. The zero-force state with both films
// carrying the shell is reached instead from the symmetric arrangement, whose approach is
// regular: the cantilever is blended from a copy of the substrate (t = 0: flat, the
// substrate's potential) into the case's cantilever (t = 1): its curvature scaled by t (a tip
// of radius Rc has radius Rc / t) and its potential's parameters interpolated linearly.
#include <functional>
#include <memory>
#include "model/model.hpp"
#include "path/equilibrium_solver.hpp"

namespace afm::path {

/// The model at homotopy parameter t in [0, 1]; t = 1 returns m's walls unchanged.
/// Throws std::invalid_argument when the two walls' potentials are not both eqn (1).
model::Model blend_cantilever(const model::Model& m, double t);

/// True when blend_cantilever applies: both walls adhesive (eqn 1) and not symmetric.
bool needs_wall_homotopy(const model::Model& m);

/// Builds a solver for another model of the same case; its unknowns must have the layout of
/// the path's own solver (the shooting solver is forced pole to pole for that).
using SolverFactory = std::function<std::unique_ptr<EquilibriumSolver>(const model::Model&)>;

} // namespace afm::path
