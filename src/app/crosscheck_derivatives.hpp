#pragma once
// `afmshell crosscheck --derivatives KEYS`: the parameter derivatives of the force curve
// (sim/curve_derivatives.hpp) of the shooting solver and the FEM, each from its own residual,
// compared at common Delta_C values at which each solver is solved exactly.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "model/case.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"
#include "path/equilibrium_solver.hpp"

namespace afm::app {

struct DerivativeTrace {
  path::EquilibriumSolver* solver;
  const path::ForceCurve* curve;
  std::string name;
  const model::Model* model = nullptr; ///< where given, exact solves must pass path::acceptable
};

struct DerivativeComparison {
  nlohmann::json json; ///< per key: max |dF_a - dF_b|, max |dF_a|, their ratio, agree
  bool agree = true;
  std::string report;  ///< lines for the terminal
};

/// dF/dkey of both solvers at Delta_C = grid [m] (each solved exactly there from its own curve),
/// compared relative to the largest |dF/dkey| of the first; `tolerance` on that ratio.
/// Throws std::runtime_error when an exact solve or a derivative fails.
DerivativeComparison compare_derivatives(const model::Case& c, const std::vector<std::string>& keys,
                                         const DerivativeTrace& a, const DerivativeTrace& b,
                                         const std::vector<double>& grid, double tolerance);

} // namespace afm::app
