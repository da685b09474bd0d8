#pragma once
// Inside the fit (analysis/fit.hpp): the residual functor over the fitted rows, its curve cache
// and Jacobian. Not part of the fit's API.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/fit.hpp"

namespace afm::analysis::detail {

/// F_model at Delta_C = t on `curve`: the curve's interpolation (sim::SimulatedCurve::force_at),
/// held at its first value below the curve's start (no model before the approach's first point,
/// or before the zero-force point of a curve without an approach); nullopt above its end.
std::optional<double> model_force_at(const sim::SimulatedCurve& curve, double t);

/// The step scale of a key held linearly whose value is 0: the shell's chi for a tension, 1
/// otherwise (SI).
double natural_scale(const model::Case& c, const std::string& key);

/// The fitted rows and the internal parameters x = (free keys..., d0 / contact_scale).
class FitProblem {
 public:
  FitProblem(model::Case start, std::vector<FreeParameter> keys, bool contact, double contact_scale,
             std::vector<double> delta_c, std::vector<double> force, CurveFn simulate, DerivativeFn derivatives);

  std::size_t rows() const { return delta_c_.size(); }
  std::size_t size() const { return keys_.size() + (contact_ ? 1 : 0); }
  const std::vector<FreeParameter>& keys() const { return keys_; }
  bool contact() const { return contact_; }
  double contact_scale() const { return contact_scale_; }
  const std::vector<double>& delta_c() const { return delta_c_; }
  const std::vector<double>& force() const { return force_; }

  /// The case at x (free keys set, max_deformation past the largest shifted Delta_C). Throws
  /// std::invalid_argument when x breaks a key's rule (a linear key stepped out of range).
  model::Case case_at(const std::vector<double>& x) const;
  double contact_offset(const std::vector<double>& x) const;
  /// SI values of the free keys at x.
  std::vector<double> key_values(const std::vector<double>& x) const;

  /// The curve at x (cached by the free keys' values and its reach); nullptr with `why` when it
  /// fails or stops before the rows need it.
  const sim::SimulatedCurve* curve(const std::vector<double>& x, std::string& why);
  /// F_model at every row for x.
  bool model_forces(const std::vector<double>& x, std::vector<double>& F, std::string& why);
  /// dF/dx_j at every row [N per unit of x_j], J[row][j].
  bool jacobian(const std::vector<double>& x, std::vector<std::vector<double>>& J, std::string& why);

  /// Keeps the rows with keep[i].
  void keep_rows(const std::vector<bool>& keep);

 private:
  struct Cached {
    std::vector<double> values; ///< the free keys' SI values
    double reach = 0;           ///< Delta_C [m] the curve was asked to reach
    model::Case c;              ///< the case traced (its max_deformation is the reach)
    std::shared_ptr<sim::SimulatedCurve> curve;
    std::string failure;        ///< empty when the curve is usable
  };
  model::Case start_;
  std::vector<FreeParameter> keys_;
  bool contact_;
  double contact_scale_;
  std::vector<double> delta_c_, force_;
  CurveFn simulate_;
  DerivativeFn derivatives_;
  std::vector<Cached> cache_; ///< the last few curves, newest last
  const Cached* cached(const std::vector<double>& x, std::string& why);
};

} // namespace afm::analysis::detail
