#pragma once
// The shell equations of shell_equations.hpp as a SegmentProblem: what the integrators see.
#include "observe/meridian.hpp"
#include "shooting/segment_problem.hpp"
#include "shooting/shell_equations.hpp"

namespace afm::shooting {

/// Quadratures accumulated along the meridian: the observable layer's integrands, in its order.
constexpr int N_QUADS = observe::N_DENSITIES;

/// The shell at s0 for the state y (the closure's stretches, strains and tensions); nonzero
/// where the closure fails there.
int meridian_point(const model::Model& m, double s0, const double* y, double zcs, observe::MeridianPoint& p);

class ShellSystem final : public SegmentProblem {
 public:
  explicit ShellSystem(const model::Model& m) : m_(m) {}
  void set_parameters(double p, double zcs) { p_ = p; zcs_ = zcs; }

  int n_states() const override { return N_STATES; }
  int n_params() const override { return N_PARAMS; }
  int n_quadratures() const override { return N_QUADS; }
  int rhs(double s, const double* y, double* ydot) const override {
    return shell_rhs<double>(m_, s, y, p_, zcs_, ydot);
  }
  int jacobian(double s, const double* y, double* J, double* Jp) const override {
    return rhs_jacobian(s, y, nullptr, J, Jp);
  }
  int rhs_jacobian(double s, const double* y, double* ydot, double* J, double* Jp) const override;
  int integrands(double s, const double* y, double* q) const override;

 private:
  const model::Model& m_;
  double p_ = 0.0, zcs_ = 0.0;
};

} // namespace afm::shooting
