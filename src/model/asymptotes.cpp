#include "model/asymptotes.hpp"

#include <algorithm>
#include <cmath>

namespace afm::model::asymptotes {

double kb_hat_from_thickness(double h_hat, double nu) { return h_hat * h_hat / (12.0 * (1.0 - nu * nu)); }

double thickness_from_kb_hat(double kb_hat, double nu) { return std::sqrt(12.0 * (1.0 - nu * nu) * kb_hat); }

double reissner_13a(double kb_hat, double delta, double youngs_hat) {
  return 8.0 * std::sqrt(youngs_hat * kb_hat) * delta;
}

double reissner_13b(double kb_hat, double delta_c, double youngs_hat) {
  return reissner_13a(kb_hat, 0.5 * delta_c, youngs_hat);
}

double reissner_slope_13b(double kb_hat, double youngs_hat) { return 4.0 * std::sqrt(youngs_hat * kb_hat); }

double reissner_range_end(double kb_hat, double fraction, double youngs_hat) {
  return std::sqrt(2.0 * fraction * std::sqrt(youngs_hat * kb_hat) / M_PI);
}

double pogorelov_coefficient() { return 12.0 * std::sqrt(3.56); }

double pogorelov_14(double kb_hat, double h_hat, double delta) {
  return pogorelov_coefficient() * std::sqrt(std::max(delta, 0.0) / h_hat) * kb_hat;
}

double buckling_delta_c_15(double h_hat) { return 2.0 * buckling_delta_over_h_15 * h_hat; }

double cubic_16a(double P0_hat, double delta) {
  if (!(P0_hat > 0)) return 0.0;
  // 1 - 1 / (x + 1) = x / (x + 1), x = 4 / (3 P0^): the same without cancellation at small x
  const double x = 4.0 / (3.0 * P0_hat);
  return 3.0 * M_PI * P0_hat * delta * delta * delta * (x / (x + 1.0));
}

double cubic_16b(double delta) { return 4.0 * M_PI * delta * delta * delta; }

double reissner_cubic_17a(double kb_hat, double P0_hat, double delta, double youngs_hat) {
  return reissner_13a(kb_hat, delta, youngs_hat) + cubic_16a(P0_hat, delta);
}

double reissner_cubic_17b(double kb_hat, double delta, double youngs_hat) {
  return reissner_13a(kb_hat, delta, youngs_hat) + cubic_16b(delta);
}

double thickness(const Model& m) { return thickness_from_kb_hat(m.bending.kb, m.bending.nu); }

AsymptoteValues at(const Model& m, double delta_c) {
  const double kb = m.bending.kb, Y = m.law.small_strain_youngs(), h = thickness(m);
  const double delta = 0.5 * delta_c;
  AsymptoteValues v;
  v.delta_c = delta_c;
  v.reissner_13b = reissner_13b(kb, delta_c, Y);
  v.pogorelov_14 = pogorelov_14(kb, h, delta);
  v.cubic_16b = cubic_16b(delta);
  v.cubic_16a = m.fluid.kind == FluidKind::Liquid ? v.cubic_16b : cubic_16a(m.fluid.P0, delta);
  v.reissner_cubic_17a = v.reissner_13b + v.cubic_16a;
  v.reissner_cubic_17b = v.reissner_13b + v.cubic_16b;
  return v;
}

std::vector<AsymptoteValues> along(const Model& m, const std::vector<double>& delta_c) {
  std::vector<AsymptoteValues> out;
  out.reserve(delta_c.size());
  for (const double d : delta_c) out.push_back(at(m, d));
  return out;
}

ShellModuli moduli_from_polymer(double E, double h, double nu) {
  return {E * h, E * h * h * h / (12.0 * (1.0 - nu * nu))};
}

PolymerShell polymer_from_moduli(double chi, double kb, double nu) {
  const double h = std::sqrt(12.0 * (1.0 - nu * nu) * kb / chi);
  return {chi / h, h};
}

double reissner_13a_si(double E, double h, double nu, double R0, double delta) {
  return 4.0 * E * h * h / std::sqrt(3.0 * (1.0 - nu * nu)) * delta / R0;
}

double pogorelov_14_si(double E, double h, double nu, double R0, double delta) {
  const double q = 1.0 - nu * nu;
  return std::sqrt(3.56 * E * E * std::pow(h, 5) * std::max(delta, 0.0) / (q * q * R0 * R0));
}

} // namespace afm::model::asymptotes
