#pragma once
// Comparison of two force-deformation curves (issue 4, `afmshell crosscheck`): two solvers on
// the same case, or afmshell against a curve exported from another code (CSV). Everything here
// is in SI units; the CLI lives in src/app/crosscheck_command.cpp.
//
// Curves are compared at common Delta_C values. A traced curve is sampled by solving exactly at
// z_cs = z_cs(F = 0) - Delta_C (each curve with its own zero-force point, eqn 7), see
// solve_at_delta_c(); only when every start fails is the value interpolated linearly along the
// traced curve. Such a sample is flagged (SampledCurve::interpolated_at) and carries an estimate
// of its interpolation error, which compare_curves() adds to the tolerance at that point and
// the report prints: a fallback is never silent.
#include <array>
#include <optional>
#include <string>
#include <vector>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include "model/model.hpp"
#include "path/continuation.hpp"

namespace afm::analysis {

/// Names of the five energies, in the order of SampledCurve::energies.
const std::array<std::string, 5>& energy_names();

/// A force-deformation curve at a list of Delta_C values (SI). Optional quantities are empty
/// when unknown (a CSV from another code carries only Delta_C and F).
struct SampledCurve {
  std::string label;
  std::vector<double> delta_c;  ///< [m], increasing
  std::vector<double> force;    ///< [N]
  std::vector<double> gas_pressure;            ///< P_G [Pa]
  std::array<std::vector<double>, 5> energies; ///< W_stretch, W_bend, W_int, W_gas, W_surface [J]
  bool buckling_known = false;                 ///< the source reports buckling at all
  std::optional<double> buckling_delta_c;      ///< [m]
  int interpolated = 0;                        ///< samples interpolated instead of solved
  /// Per sample (empty for a CSV): true where the value was interpolated along the traced
  /// curve, and the estimated error of that interpolation in F [N] (0 for exact solves):
  /// max |F''| (d - a)(b - d) / 2 over the bracket [a, b], F'' from the second divided
  /// differences of the traced points around it.
  std::vector<bool> interpolated_at;
  std::vector<double> interpolation_error;
  std::vector<std::string> how; ///< per sample: ExactSolve::how (empty for a CSV)
};

/// One exact equilibrium at Delta_C^ = d on a traced curve (dimensionless), at the cantilever
/// position z_cs(F = 0) - d. Guesses, in order, on the first bracket [i-1, i] of traced points
/// that contains d (the branch the curve reaches d on):
///  1. the state interpolated linearly between points i-1 and i (the tracer's own predictor);
///  2. the bracket end nearer to d, then the other end;
///  3. pole-height control (the tracer's control, well posed where a fixed z_cs is not), a
///     secant on the pole height until z_cs is the target to 1e-12 R0;
///  4. z_cs walked from the nearer end in 2, 4, 8, 16 substeps.
/// Before 1. existed, a Newton solve at fixed z_cs from the nearest traced point *below* d failed
/// on biSphere 1b at 12 points (17 nm apart: the film's force is stiff) and the comparison fell
/// back to interpolation.
struct ExactSolve {
  bool ok = false;
  Eigen::VectorXd u;
  path::Observables obs;
  std::string how;       ///< which guess converged, or why every one failed
  int newton_solves = 0; ///< equilibrium solves spent
};
/// With `m`, a converged state must also pass path::acceptable (path/acceptance.hpp), as every
/// point of the curve did; one that does not is refused like a failed solve and the next start
/// tried.
ExactSolve solve_at_delta_c(path::EquilibriumSolver& solver, const path::ForceCurve& curve, double d,
                            const model::Model* m = nullptr);

/// Samples a traced curve at the given Delta_C values [m] (see the header comment). When
/// last_u is given it receives the solution at the last Delta_C (empty if that was interpolated).
SampledCurve sample_curve(path::EquilibriumSolver& solver, const model::Model& m, const path::ForceCurve& curve,
                          const std::vector<double>& delta_c, const std::string& label,
                          Eigen::VectorXd* last_u = nullptr);

/// Keeps the samples with lo <= Delta_C <= hi; returns how many were dropped.
int restrict_range(SampledCurve& c, double lo, double hi);

/// Largest distance between two meridians, in the units of the profiles: between the same
/// material points (equal undeformed arclength s0, the other profile interpolated by a cubic
/// through its four nearest samples), both ways; without usable s0, the symmetric Hausdorff
/// distance (each point of one to the polyline of the other).
double profile_distance(const path::Profile& a, const path::Profile& b);

struct QuantityDiff {
  std::string name, unit;
  bool available = false;
  double max_abs = 0;    ///< largest |a - b|
  double scale = 0;      ///< largest |a| or |b| over the curve
  double rel = 0;        ///< max_abs / scale (0 when scale is 0)
  double at_delta_c = 0; ///< where max_abs is [m]
};

struct CurveComparison {
  std::string a_label, b_label;
  double tolerance = 0; ///< on |dF| / f_scale
  double f_scale = 0;   ///< largest |F| of either curve over the compared range [N]
  std::vector<double> delta_c, force_a, force_b; ///< the compared points
  double max_df = 0, max_df_rel = 0, max_df_at = 0;
  std::optional<double> parting_delta_c; ///< first Delta_C with |dF| above its allowance
  bool buckling_known_a = false, buckling_known_b = false;
  std::optional<double> buckling_a, buckling_b; ///< Delta_C at buckling [m]
  std::optional<double> shape_distance;         ///< [m], filled by the caller (profile_distance)
  double shape_at_delta_c = 0;                  ///< [m], the last compared Delta_C
  std::vector<QuantityDiff> others; ///< P_G and the five energies
  /// Per point: interpolated in a or b (not solved exactly), and the allowance |dF| must meet:
  /// tolerance * f_scale plus both samples' interpolation-error estimates [N].
  std::vector<bool> interpolated;
  std::vector<double> allowance;
  int interpolated_points = 0;
  bool within_allowance = true; ///< |dF| <= allowance at every point
  bool agree() const { return !delta_c.empty() && within_allowance; }
};

/// Compares two curves sampled at the same Delta_C values (throws otherwise).
CurveComparison compare_curves(const SampledCurve& a, const SampledCurve& b, double tolerance);

nlohmann::json to_json(const CurveComparison& c);
/// The point table and the summary, for stdout.
std::string format_report(const CurveComparison& c);

/// Reads a force-deformation curve exported from another code: CSV (comma, semicolon or tab),
/// '#' comment lines before the header, a header naming a deformation column (delta_c,
/// deformation, displacement, indentation, compression) and a force column (force, load), each
/// with its unit as a suffix (delta_c_m) or in brackets (Deformation (nm), force [uN]); lengths
/// m/mm/um/nm, forces N/mN/uN/nN/pN. Other columns are ignored. Throws std::runtime_error
/// naming the file, the header and what is allowed.
SampledCurve read_force_csv(const std::string& path);

} // namespace afm::analysis
