#pragma once
// The sim-to-real gap diagnosis (issue 13; docs/diagnosis.md, INVERSE.md section 3): where a
// measured curve departs from the base model, which effect of the library (model/effects.hpp)
// explains it, and how far the gap shrinks once that effect is added.
//
//   noise floor   sigma: --noise, else the data's baseline noise (instrument files), else
//                 pooled from the rows before contact (first differences) and the base fit's
//                 residual on the contact rows (pooled_noise);
//   where         the base fit on the trusted part (Delta_C <= trusted_fraction x the largest
//                 Delta_C, and before the start curve's first buckle), its prediction of the
//                 rest; the onset is the hinge change point of r_i / sigma;
//   which         every candidate effect refitted with the base keys over the whole curve;
//                 Lambda = (rss_0 - rss_k) / sigma^2 ~ chi^2(p_k) under "no effect" (nested);
//                 AIC/BIC from analysis::fit_statistics;
//   verdict       "none" | an effect name | "unexplained" (rules in docs/diagnosis.md).
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "analysis/deformation_data.hpp"
#include "analysis/fit.hpp"
#include "model/case.hpp"

namespace afm::analysis {

/// The noise floor pooled from the rows before contact (first differences) and the residual
/// r_i at x_i of the fit over the contact rows (each row against the line through its
/// neighbours), so that every row of the curve counts, not the few before contact.
struct NoiseEstimate {
  std::optional<double> sigma; ///< nullopt with fewer than 4 terms
  int baseline_terms = 0, residual_terms = 0, clipped = 0;
};
NoiseEstimate pooled_noise(const std::vector<double>& baseline, const std::vector<double>& x,
                           const std::vector<double>& r);

/// Structure left in a residual r_i at x_i of noise sigma: the drop of chi^2 when a polynomial
/// of `degree` (Legendre basis over the rows' range) is fitted to r / sigma, and its p-value
/// against chi^2(degree + 1), the law of that drop when r is white noise. A small p says the
/// model leaves a smooth discrepancy: it does not explain the curve.
struct LackOfFit {
  bool tested = false; ///< false with fewer than 2 (degree + 1) rows
  int degree = 3;
  double delta_chi2 = 0, p = 1;
};
LackOfFit lack_of_fit(const std::vector<double>& x, const std::vector<double>& r, double sigma, int degree = 3);

/// The hinge change point of standardised residuals z_i at positions x_i (ascending):
/// z = 0 before x_k, z = b (x - x_k) after, fitted by least squares for every k.
struct ChangePoint {
  bool found = false;       ///< Delta chi^2 above the threshold
  std::size_t index = 0;    ///< first row of the gap
  double onset = 0;         ///< x_k
  double lo = 0, hi = 0;    ///< x_k with chi^2 within 2 of the best (likelihood profile, ~95 %)
  double delta_chi2 = 0;    ///< sum z^2 - rss(best hinge)
  double threshold = 0;     ///< 2 ln n + 6: a Bonferroni-type bar for a scan over n positions
};
ChangePoint hinge_change_point(const std::vector<double>& x, const std::vector<double>& z);
/// The same scan for residuals r with covariance cov (n x n, positive definite), by generalised
/// least squares: Delta chi^2(k) = (h_k^T cov^-1 r)^2 / (h_k^T cov^-1 h_k). With
/// cov = sigma^2 I + G C G^T (G: the curve's derivatives at the rows, C: the trusted fit's
/// covariance of the base keys) a residual that a change of the base keys within their
/// uncertainty explains is no gap, however coherent along the curve; a diagonal cov gives
/// hinge_change_point(x, r / sqrt(cov_ii)).
ChangePoint hinge_change_point(const std::vector<double>& x, const std::vector<double>& r,
                               const Eigen::MatrixXd& cov);

/// A one-key scan of a candidate's start (docs/diagnosis.md, method step 6): `rss` at each of
/// `values`, ordered from the weakest effect to the strongest, stopping at the first value whose
/// sum of squares exceeds `factor` x the best before it and that best + `margin`; a stronger
/// effect is taken to fit worse still. `rss` returns +inf where the curve cannot be had.
struct ScanResult {
  std::size_t best = 0;  ///< index into values of the smallest sum of squares
  double rss = 0;        ///< that sum (+inf when every value failed)
  std::size_t tried = 0; ///< values evaluated
};
ScanResult scan_weakest_first(const std::vector<double>& values, const std::function<double(double)>& rss,
                              double factor, double margin);

struct DiagnoseOptions {
  std::vector<std::string> free;        ///< base keys; empty: the case's form's moduli
  std::optional<double> noise;          ///< sigma [N]
  double trusted_fraction = 0.3;        ///< of the largest Delta_C, for the "where" fit
  std::vector<std::string> exclude;     ///< effects left out of the library (leave-one-out)
  bool physical = true;                 ///< physical and core candidates (need new solves)
  int curve_points = 40;
  int max_iterations = 30;
  int threads = 1;                      ///< candidates refitted at once (each is independent)
  CurveSource source;                   ///< the physics (sim::simulate by default); tests inject
  std::function<void(const std::string&)> progress;
};

struct CandidateResult {
  std::string effect;
  std::string kind;                     ///< physical | measurement | core
  std::string status = "skipped";       ///< converged | not-converged | failed | skipped
  std::string reason;
  std::vector<std::string> keys;        ///< its parameters (case keys)
  nlohmann::json parameters = nlohmann::json::object(); ///< {key: {value, stderr, plausible}}
  double delta_aic = 0, delta_bic = 0, lrt = 0, lrt_p = 1;
  double rms_before_N = 0, rms_after_N = 0, max_before_N = 0, max_after_N = 0;
  double chi2_dof = 0;
  double lack_of_fit_p = 1;             ///< structure left in its residual (lack_of_fit)
  bool fitted = false;                  ///< a fit came back (its statistics are set)
  int iterations = 0, curves = 0;       ///< of its fit (curves: solves asked for, cached or not)
  double seconds = 0;                   ///< wall time of its fit
  bool separable = true, plausible = true;
  std::string confounded_with;          ///< a base key or another candidate
  std::vector<std::optional<double>> model; ///< at every data row
};

struct Diagnosis {
  std::string status = "failed", reason;
  std::string verdict;                  ///< effect name | none | unexplained
  std::string verdict_reason;
  double noise_N = 0;
  std::string noise_source;
  double base_chi2_dof = 0;
  double base_lack_of_fit_p = 1;        ///< structure left in the base fit's residual
  ChangePoint change;
  std::array<double, 2> gap_range_m{};
  std::string regime, region;           ///< region: contact | transition (Fig. 3b), at the onset
  std::string region_detail;
  std::optional<double> pressure_share; ///< P_over pi a^2 / F of the predicted shell at the onset
  FitResult trusted, base;              ///< base fit on the trusted part; base over the whole curve
  std::vector<CandidateResult> ranking; ///< best first; skipped last
  std::vector<std::string> notes;
  std::vector<std::string> absorbed_by_base; ///< fitted candidates not separable from the base keys
  /// (effect, the verdict with it left out of the library): leave-one-out from this run's fits
  std::vector<std::pair<std::string, std::string>> leave_one_out;
  double seconds = 0;
};

/// The default base keys of the case's form (lipid: area_dilatation_modulus, bending_modulus;
/// polymer: youngs_modulus).
std::vector<std::string> default_free_keys(const model::Case& c);

/// Throws std::invalid_argument for bad input (as fit does); a failed base fit is a Diagnosis
/// with status "failed".
Diagnosis diagnose(const DeformationData& data, const model::Case& c, const DiagnoseOptions& o);

/// The contract of issue 13 item 2.
nlohmann::json diagnosis_json(const Diagnosis& d);
/// The page a person reads: verdict first, the figure, the candidates.
std::string diagnosis_markdown(const Diagnosis& d);
/// delta_c_m, force_N, base_N, trusted_N, corrected_N (the top candidate), in_gap
std::string diagnosis_csv(const Diagnosis& d);

} // namespace afm::analysis
