#include "model/measurement_effects.hpp"

#include <stdexcept>
#include <string>

namespace afm::model {

bool MeasurementEffects::any() const {
  return cantilever_stiffness.has_value() || contact_offset != 0.0 || force_offset != 0.0 || force_tilt != 0.0 ||
         sensitivity_scale != 1.0;
}

MeasuredPoint measure(const MeasurementEffects& e, double delta_c, double force) {
  MeasuredPoint p;
  p.delta = delta_c + e.contact_offset;
  if (e.cantilever_stiffness) p.delta += force / *e.cantilever_stiffness;
  p.force = e.sensitivity_scale * force + e.force_offset + e.force_tilt * p.delta;
  return p;
}

MeasuredPoint unmeasure(const MeasurementEffects& e, double delta_measured, double force_measured) {
  MeasuredPoint p;
  p.force = (force_measured - e.force_offset - e.force_tilt * delta_measured) / e.sensitivity_scale;
  p.delta = delta_measured - e.contact_offset;
  if (e.cantilever_stiffness) p.delta -= p.force / *e.cantilever_stiffness;
  return p;
}

MeasurementDerivatives measure_derivatives(const MeasurementEffects& e, double delta_c, double force) {
  MeasurementDerivatives d;
  const double b = e.force_tilt;
  const MeasuredPoint p = measure(e, delta_c, force);
  if (e.cantilever_stiffness) {
    const double kc = *e.cantilever_stiffness;
    d.ddelta_dF = 1.0 / kc;
    d.ddelta_dkc = -force / (kc * kc);
  }
  d.dforce_dF = e.sensitivity_scale + b * d.ddelta_dF;
  d.dforce_dkc = b * d.ddelta_dkc;
  d.dforce_doffset = b;
  d.dforce_db = p.delta;
  d.dforce_ds = force;
  return d;
}

namespace {
void check_lengths(const std::vector<double>& delta, const std::vector<double>& force, const char* what) {
  if (delta.size() != force.size())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(delta.size()) + " displacements but " +
                                std::to_string(force.size()) + " forces");
}
} // namespace

void apply_measurement(const MeasurementEffects& e, std::vector<double>& delta, std::vector<double>& force) {
  check_lengths(delta, force, "apply_measurement");
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const MeasuredPoint p = measure(e, delta[i], force[i]);
    delta[i] = p.delta;
    force[i] = p.force;
  }
}

void remove_measurement(const MeasurementEffects& e, std::vector<double>& delta, std::vector<double>& force) {
  check_lengths(delta, force, "remove_measurement");
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const MeasuredPoint p = unmeasure(e, delta[i], force[i]);
    delta[i] = p.delta;
    force[i] = p.force;
  }
}

} // namespace afm::model
