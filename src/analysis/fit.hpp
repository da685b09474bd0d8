#pragma once
// The full-model fit (issue 11 items 4, 7; docs/fitting.md): the simulated curve fitted to a
// measured force-deformation curve by GSL's trust-region Levenberg-Marquardt.
//
// Measurement model: the force at the data's Delta_C is F_model(Delta_C + d0; p), p the free
// case keys, d0 a contact-point shift (nuisance, on unless fixed): the same simulated curve
// re-interpolated, no new solve. Least squares in force at the measured Delta_C, equal weights.
// Internal parameters: x = ln(|p| / |p_start|) for keys whose value must keep its sign
// (sim::Sign::Positive / Negative), so no step can make them invalid; x = p / scale for the
// others; x = d0 / Delta_C,max for the shift.
//
// Everything here is SI; the CLI is src/app/fit_command.cpp.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "analysis/deformation_data.hpp"
#include "model/case.hpp"
#include "sim/simulate.hpp"

namespace afm::analysis {

/// A model curve of a case (sim::simulate by default).
using CurveFn = std::function<sim::SimulatedCurve(const model::Case&)>;

/// The parameter derivatives of the model force: dF/dkey [N per SI unit of the key] at each
/// Delta_C of `points_m` (dF_dkey[k][i], keys in the order given), for the case `c` whose curve
/// `curve` is (as the CurveFn returned it). False with `why` when they cannot be had.
using DerivativeFn = std::function<bool(const model::Case& c, const std::vector<std::string>& keys,
                                        const sim::SimulatedCurve& curve, const std::vector<double>& points_m,
                                        std::vector<std::vector<double>>& dF_dkey, std::string& why)>;

/// Where the fit gets its curves and their derivatives: the only place it touches the physics.
struct CurveSource {
  CurveFn simulate;        ///< empty: sim::simulate
  DerivativeFn derivatives; ///< empty: finite_difference_derivatives(simulate, FitOptions::fd_step)
};

/// Derivatives by differences of whole curves traced by `simulate`: key p stepped to
/// p exp(step) for a key kept in its logarithm, else by step x max(|p|, natural scale); forward
/// differences (central when `central`), backward where the forward curve fails.
DerivativeFn finite_difference_derivatives(CurveFn simulate, double step = 1e-4, bool central = false);

/// The curve's own derivatives by the implicit-function theorem (sim::SimulateOptions::
/// derivatives, issue 9 item 7): a source whose curves carry dF/dkey for `keys`, interpolated
/// at the fit's points. Points before the zero-force point (the approach) are not covered:
/// their derivatives are taken as 0, the value at Delta_C = 0.
CurveSource implicit_derivative_source(const std::vector<std::string>& keys);

/// How a free key is held internally: x = ln(v / scale), ln(-v / scale), ln((v - 1) / scale)
/// (a key that is at least 1, e.g. prestretch: its strain v - 1 in its logarithm), v / scale.
enum class Transform { Log, NegativeLog, LogAboveOne, Linear };

struct FreeParameter {
  std::string key;      ///< canonical case-file name, or "contact_offset_m"
  Transform transform = Transform::Linear;
  double scale = 1;     ///< |start| (Log, NegativeLog), start - 1 (LogAboveOne) or the step scale (Linear)
};

/// The key's internal form for a fit of `c` (started at c's value). Throws std::invalid_argument
/// for an unknown key (listing the allowed ones), one that does not apply to the case (saying
/// why), or a key whose start value is 0 where the fit works in its logarithm.
FreeParameter free_parameter(const model::Case& c, const std::string& key);
double to_internal(const FreeParameter& p, double value);
double to_value(const FreeParameter& p, double x);
/// d value / d x at x.
double value_per_internal(const FreeParameter& p, double x);

/// Delta_C limits of the fitted rows [m]; an open end is nullopt.
struct DeltaRange {
  std::optional<double> from, to;
};

/// Parses FROM:TO, two lengths with units ("0:150nm", "20 nm:1.5um", "-10nm:", ":150nm",
/// "0:1.5e-7"). A bare number takes the unit of the other end where it has one, else metres;
/// either end may be empty (open). Throws std::invalid_argument naming `option`, the text and
/// what is allowed for a missing ':', a bad number or unit, or FROM >= TO.
DeltaRange parse_range(const std::string& text, const std::string& option = "--range");

struct FitOptions {
  std::vector<std::string> free; ///< case-file keys (sim/case_keys.hpp)
  bool fit_contact = true;       ///< the contact shift d0 (--fix-contact turns it off)
  DeltaRange range;
  int max_iterations = 50;
  std::string start = "estimate"; ///< "estimate" (analysis::estimate, falling back to the case) | "case"
  std::string route = "auto";     ///< the estimator's route for the start
  double fd_step = 1e-4;          ///< finite-difference step in ln p (docs/fitting.md)
  int curve_points = 0;           ///< points of each simulated curve (0: the case's [run] points)
  int profile_points = 4;         ///< along the weakest direction, at +-1, +-2 ... sigma (0: none)
  double spring_constant_uncertainty = 0.15; ///< relative, for the calibration's effect
  /// [N^2] > 0: converged once three LM iterations lower sum r^2 by less than this (the
  /// diagnosis passes 0.1 sigma^2); 0: the relative tests alone (docs/fitting.md)
  double stall_rss = 0;
  CurveSource source;
  /// After every curve: curves so far, LM iterations so far, the best rms [N] so far.
  std::function<void(int curves, int iteration, double rms_N)> progress;
};

/// One estimated quantity.
struct FitValue {
  std::string name;          ///< case-file key, or "contact_offset_m"
  double start = 0, value = 0; ///< SI
  std::optional<double> stderr_; ///< SI, from the covariance (none when it is singular)
};

/// Goodness of fit of n residuals with k fitted parameters (Gaussian errors of unknown
/// variance, sigma^2 counted as one more parameter): docs/fitting.md.
struct FitStatistics {
  int n = 0, k = 0;
  double rss = 0;  ///< sum of squared residuals [N^2]
  double rms = 0;  ///< sqrt(rss / n) [N]
  double s2 = 0;   ///< rss / (n - k), the residual variance [N^2]
  double r2 = 0;   ///< 1 - rss / sum (F - mean F)^2
  double aic = 0;  ///< n ln(2 pi rss / n) + n + 2 (k + 1)
  double bic = 0;  ///< n ln(2 pi rss / n) + n + (k + 1) ln n
};
/// Throws std::invalid_argument when sizes differ or n <= k.
FitStatistics fit_statistics(const std::vector<double>& data, const std::vector<double>& model, int k);
/// The same from n, k, the sum of squared residuals and the total sum of squares about the
/// mean. Throws std::invalid_argument when n <= k.
FitStatistics fit_statistics(int n, int k, double rss, double tss);

struct FitResult {
  std::string status = "failed"; ///< "converged" | "not-converged" | "failed"
  std::string reason;            ///< how it converged, or why not
  std::vector<std::string> free; ///< the free keys, canonical
  std::vector<FitValue> values;  ///< the free keys, then contact_offset_m when fitted
  model::Case fitted;            ///< the case with the fitted values
  std::array<double, 2> range_m{}; ///< Delta_C of the first and last fitted row
  std::vector<double> delta_c, force;       ///< every data row [m], [N]
  std::vector<bool> fitted_row;             ///< rows in the fit
  std::vector<std::optional<double>> model; ///< F_model(Delta_C + d0) [N] where the curve covers it
  FitStatistics stats;
  double noise_N = 0;
  std::string noise_source;      ///< "baseline" (the data's) | "residual"
  std::vector<std::vector<double>> correlation; ///< in the order of `values`; empty when singular
  int iterations = 0, curves = 0, failed_curves = 0;
  nlohmann::json start = nlohmann::json::object();          ///< source and values of the start
  nlohmann::json profile = nullptr;                         ///< chi^2 along the weakest direction
  nlohmann::json spring_constant = nullptr;                 ///< the calibration's effect
  std::vector<std::string> notes;
  bool converged() const { return status == "converged"; }
};

/// The checks of fit() that do not depend on the data: the options, the case (make_model), the
/// start's route, the free keys. Returns the free keys, canonical. Throws std::invalid_argument.
std::vector<std::string> check_fit_request(const model::Case& c, const FitOptions& options);

/// Fits `c`'s curve to `data`. Throws std::invalid_argument for bad input (free keys, range,
/// too few rows in the range, options, a case make_model rejects); a start curve that fails
/// or an iteration that cannot go on is a result with status "failed" and the reason.
FitResult fit(const DeformationData& data, const model::Case& c, const FitOptions& options);

/// The output contract (issue 11 item 7): one {"value", "stderr"} per estimated property keyed
/// by its case-file name, contact_offset_m, free, range_m, r2, aic, bic, rms_N, noise_N,
/// correlation {names, matrix}, start, iterations, curves, status, reason, profile,
/// spring_constant, notes.
nlohmann::json fit_json(const FitResult& r);

/// delta_c_m, force_N, model_N, residual_N, fitted (1/0): every data row, empty cells where
/// the model does not cover it.
std::string fit_csv(const FitResult& r);

} // namespace afm::analysis
