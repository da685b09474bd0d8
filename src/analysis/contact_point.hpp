#pragma once
// Baseline and contact point of a measured approach curve, and the force-deformation curve
// (Delta_C, F) the model is compared with (docs/data-import.md).
//
// Travel u = s (h_0 - h) along the approach, s = +1 when the height falls toward the sample.
// Baseline F_b = a + b h (offset and tilt), fitted on the non-contact part and subtracted only
// up to the contact point u_c: F_corr(u) = F(u) - F_b(min(u, u_c)).
// Delta_C = (u - u_c) - F_corr / k: the cantilever's travel after contact minus its
// deflection, the total deformation of the shell (both poles; Delta_C/2 per pole in the
// symmetric arrangement), as curve.csv's delta_c_m.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/force_curve.hpp"

namespace afm::analysis {

enum class ContactMethod {
  /// F = a + b min(u, u_c) + c1 d + c2 d^2 + c3 d^3, d = max(u - u_c, 0), least squares over the
  /// approach up to `fit_fraction` of the force rise; u_c minimises the residual sum of
  /// squares, its 1-sigma uncertainty is where that sum rises by the residual variance.
  PiecewiseFit,
  /// The baseline of PiecewiseFit, then the last upward zero crossing of F - F_b before the
  /// force maximum (past an adhesive jump-in: the model's Delta_C = 0 is its zero-force
  /// point, eqn 7); uncertainty noise / local slope.
  ZeroForce,
};

struct ContactOptions {
  ContactMethod method = ContactMethod::PiecewiseFit;
  std::optional<double> contact_height; ///< [m] in the height coordinate: skips the search
  double fit_fraction = 0.3;            ///< share of the force rise the piecewise fit uses
};

struct ContactResult {
  std::string method;              ///< piecewise-fit | zero-force | given
  double contact_height = 0;       ///< [m], the file's height coordinate
  double contact_uncertainty = 0;  ///< [m], 1 sigma; 0 when given
  double baseline_offset = 0;      ///< a [N] of F_b = a + b h
  double baseline_slope = 0;       ///< b [N/m], the tilt
  double noise = 0;                ///< [N], rms residual of the fit
  double travel_sign = 1;          ///< s
  std::size_t fitted_points = 0;   ///< approach points in the fit
  std::size_t contact_row = 0;     ///< first approach row at or past the contact (index into rows)
  std::vector<std::size_t> rows;   ///< the approach's rows in the curve, file order
  std::vector<double> delta_c;     ///< [m], negative before contact
  std::vector<double> force;       ///< [N], baseline-corrected
};

/// `height`, `force` of the approach in file order; k [N/m]. Throws std::invalid_argument
/// for fewer than 10 points, a height that does not move, no rise of the force above the
/// noise (no contact), or a given contact height outside the approach.
ContactResult baseline_and_contact(std::span<const double> height, std::span<const double> force,
                                   double spring_constant, const ContactOptions& options);

/// The same on segment 0 (approach/extend) of an imported curve, with its travel height
/// (piezo, else measured) and spring constant.
ContactResult baseline_and_contact(const io::ForceCurve& curve, const ContactOptions& options);

} // namespace afm::analysis
