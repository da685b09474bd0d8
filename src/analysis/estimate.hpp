#pragma once
// The paper's analytic estimators (section II-B, issue 11 item 3): shell properties from a
// measured force-deformation curve by the laws of model/asymptotes.hpp, each fitted over a
// range chosen by a stated rule (docs/estimate.md).
//
// Routes:
//   reissner           eqn (13b): the initial slope gives sqrt(chi kb) ~ E h^2; E with h from
//                      the case (polymer form) or kb with chi from the case (lipid form)
//   reissner+buckling  eqns (13b), (15): polymer form; the buckling point gives h = Delta / 2.5
//                      (Delta = Delta_C / 2), then E from the slope
//   reissner+pogorelov eqns (13b), (14): polymer form; the Reissner slope (E h^2) and the
//                      Pogorelov coefficient after buckling (E h^(5/2)) give E and h
//   reissner+cubic     eqn (17a) (gas core, P0 = PA + 2 gamma / R0 from the case) or (17b)
//                      (liquid core): F = a Delta_C + C Delta_C^3 over the small-to-moderate
//                      range gives chi and kb together (E and h in the polymer form)
//   cubic              eqn (16a) / (16b) alone: F = C Delta_C^3 gives chi (E with h from the
//                      case in the polymer form); the capsules' rule, kb^ << 1
//   auto               polymer form with a gas core: reissner+buckling when the data show a
//                      buckling point, else reissner; lipid form with a gas core:
//                      reissner+cubic; liquid core: cubic
//
// Delta_C is the cantilever's travel (both poles); the laws take the per-pole Delta =
// Delta_C / 2 of the equatorially symmetric arrangement. For a spherical or other non-flat
// tip the same split is used and a note says the laws assume two flat walls.
// Everything here is SI.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "analysis/deformation_data.hpp"
#include "model/case.hpp"

namespace afm::analysis {

/// A value [SI] with its 1-sigma standard error where a least-squares fit gives one.
struct EstimatedValue {
  double value = 0;
  std::optional<double> stderr_;
};

/// One fitted law of a route.
struct RouteFit {
  std::string law;                 ///< equation: "13b", "15", "14", "16a", "16b", "17a", "17b"
  std::string form;                ///< what was fitted, e.g. "F = k Delta_C"
  std::string rule;                ///< how the range was chosen
  std::array<double, 2> range_m{}; ///< Delta_C [m] of the first and last point used
  int points = 0;
  std::map<std::string, EstimatedValue> parameters; ///< SI, names carry units: "slope_N_per_m"
  std::optional<double> r2;        ///< coefficient of determination (none for a point)
  std::optional<double> rss_N2;    ///< sum of squared force residuals (none for a point)
  int parameters_fitted = 0;       ///< coefficients of the least squares (0 for a point)
};

struct EstimateResult {
  std::string route;               ///< the route applied ("auto" resolved)
  std::string status = "failed";   ///< "ok" | "failed"
  std::string reason;              ///< why it failed (empty when ok)
  /// Keyed by case-file names: youngs_modulus, thickness (polymer form) or
  /// area_dilatation_modulus, bending_modulus (lipid form); only those the route estimates.
  std::map<std::string, EstimatedValue> properties;
  std::vector<RouteFit> fits;
  std::array<double, 2> range_m{}; ///< Delta_C [m] spanned by all fits
  std::optional<double> r2;        ///< the smallest R^2 among the fits
  /// The route's force least squares together (rows, coefficients and RSS summed over its
  /// fits; a buckling point is none): sqrt(RSS / n) [N] and AIC, BIC as fit.json's.
  std::optional<double> rms_N, aic, bic;
  double noise_N = 0;              ///< the branch's force noise sigma [N]
  std::string noise_source;        ///< "data" (the import's baseline rms) | "scatter"
  /// Correlation of the estimated properties (the delta method's covariance), in the order of
  /// correlation_names; NaN where a standard error is 0.
  std::vector<std::string> correlation_names;
  std::vector<std::vector<double>> correlation;
  /// Derived groups: chi_N_per_m, kb_N_m, E h^2, equivalent thickness, kb_hat, PA_hat,
  /// P0_hat, gamma_hat, buckling Delta / h, ...
  nlohmann::json groups = nlohmann::json::object();
  std::vector<std::string> notes;  ///< assumptions made (arrangement, rows left out, ...)
  bool ok() const { return status == "ok"; }
};

/// Route names, without "auto".
const std::vector<std::string>& estimate_routes();

/// Throws std::invalid_argument for an unknown route (listing the allowed ones) or a route the
/// case's form does not allow (polymer routes on a lipid-form case), as estimate() does.
void check_estimate_route(const std::string& route, const model::Case& c);

/// The route "auto" resolves to for this data and case (see above).
std::string default_route(const DeformationData& data, const model::Case& c);

/// Applies `route` ("auto" or one of estimate_routes()). Throws std::invalid_argument for an
/// unknown route (listing the allowed ones), a route the case's form does not allow (polymer
/// routes on a lipid-form case), or a case make_model rejects. A route the data cannot carry
/// (too few points in a range, no buckling point, a cubic term of the wrong sign, ...) is
/// returned with status "failed" and the reason.
EstimateResult estimate(const DeformationData& data, const model::Case& c, const std::string& route = "auto");

/// The case with the estimated properties set (sim::set_key), to start a fit or simulate.
/// Throws std::invalid_argument when the result is not ok.
model::Case apply_estimate(model::Case c, const EstimateResult& r);

/// The output contract of issue 11 item 7: one {"value", "stderr"} object per property keyed
/// by its case-file name, plus route, range_m, r2, status, reason, fits, groups, notes.
nlohmann::json estimate_json(const EstimateResult& r);

} // namespace afm::analysis
