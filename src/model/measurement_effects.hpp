#pragma once
// Measurement effects: what an AFM reports instead of the model's (Delta_C, F), in SI
// (INVERSE.md section 1; docs/effects.md). Pure functions, exact and invertible:
//
//   Delta_measured = Delta_C + F / k_c + d0      cantilever_stiffness k_c (deflection left in),
//                                                contact_offset d0 (a wrong contact point)
//   F_measured     = s F + a + b Delta_measured  sensitivity_scale s (a wrong deflection
//                                                sensitivity), force_offset a and force_tilt b
//                                                (the baseline's offset and slope)
//
// F is the model's force (positive repulsive), Delta_C its cantilever translation (eqn 7).
// Every effect at its off value (k_c absent = infinitely stiff, d0 = a = b = 0, s = 1) leaves
// the curve unchanged, bit for bit.
#include <optional>
#include <vector>

namespace afm::model {

struct MeasurementEffects {
  std::optional<double> cantilever_stiffness; ///< k_c [N/m]; absent: the deflection was removed
  double contact_offset = 0.0;                ///< d0 [m]
  double force_offset = 0.0;                  ///< a [N]
  double force_tilt = 0.0;                    ///< b [N/m]
  double sensitivity_scale = 1.0;             ///< s [-]

  /// True when any effect differs from its off value.
  bool any() const;
};

struct MeasuredPoint {
  double delta = 0.0; ///< Delta_measured [m]
  double force = 0.0; ///< F_measured [N]
};

/// The instrument's point for the model's (Delta_C, F).
MeasuredPoint measure(const MeasurementEffects& e, double delta_c, double force);
/// The model's (Delta_C, F) for an instrument's point: the exact inverse of measure().
MeasuredPoint unmeasure(const MeasurementEffects& e, double delta_measured, double force_measured);

/// Derivatives of measure() at one point, for the fit's chain rule: with respect to the
/// model's force F (at fixed Delta_C) and to each effect parameter.
struct MeasurementDerivatives {
  double ddelta_dF = 0.0, dforce_dF = 0.0;
  double ddelta_dkc = 0.0, dforce_dkc = 0.0; ///< zero when k_c is absent
  double ddelta_doffset = 1.0, dforce_doffset = 0.0;
  double dforce_da = 1.0;
  double dforce_db = 0.0;
  double dforce_ds = 0.0;
};
MeasurementDerivatives measure_derivatives(const MeasurementEffects& e, double delta_c, double force);

/// measure() on a whole SI curve, in place: delta (Delta_C [m]) becomes Delta_measured and
/// force (F [N]) F_measured. Throws std::invalid_argument when the lengths differ.
void apply_measurement(const MeasurementEffects& e, std::vector<double>& delta, std::vector<double>& force);
/// unmeasure() on a whole curve, in place: the exact inverse of apply_measurement().
void remove_measurement(const MeasurementEffects& e, std::vector<double>& delta, std::vector<double>& force);

} // namespace afm::model
