#pragma once
// Inside the fit: what is reported beyond the estimates (docs/fitting.md): the covariance and
// correlations, the profile of chi^2 along the weakest direction, the spring constant's effect.
#include <functional>
#include <nlohmann/json.hpp>

#include "analysis/fit_lm.hpp"

namespace afm::analysis::detail {

/// s^2 (J^T J)^-1 in x, s^2 = rss / (n - p); empty when J^T J is singular.
std::vector<std::vector<double>> internal_covariance(const std::vector<std::vector<double>>& J,
                                                     const std::vector<double>& residual);

/// chi^2 along the eigenvector of the free keys' covariance block with the largest eigenvalue
/// (the Schur complement's weakest direction, the contact shift re-fitted at every point) at
/// t = +-1, +-2, ... standard deviations: one curve per point.
nlohmann::json profile_weakest_direction(FitProblem& problem, const LmOutcome& lm,
                                         const std::vector<std::vector<double>>& covariance, int points);

/// The parameters' first-order shift when every force scales by 1 +- eps (a spring constant
/// off by eps; Delta_C = travel - deflection does not depend on k): dx = (J^T J)^-1 J^T (eps F).
nlohmann::json spring_constant_effect(const FitProblem& problem, const LmOutcome& lm, const DeformationData& data,
                                      double eps);

} // namespace afm::analysis::detail
