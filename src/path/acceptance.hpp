#pragma once
// What an equilibrium must satisfy to count as a state of the curve (issue 10 item 4): every
// observable finite and neither film thinned into its potential's regularised zone (eqn 3 below
// delta_reg is a numerical continuation, not physics). Applied to every state the path follower
// accepts and to the snapshot shapes.
#include <string>
#include "model/model.hpp"
#include "path/equilibrium_solver.hpp"

namespace afm::path {

/// True when o is an acceptable state of m; otherwise false and `why` says which check failed.
/// Each film is checked at its smallest gap (Observables::min_gap, substrate_min_gap: anywhere
/// on the meridian, so that a film thinned around a dimple is seen at either wall).
bool acceptable(const Observables& o, const model::Model& m, std::string& why);

} // namespace afm::path
