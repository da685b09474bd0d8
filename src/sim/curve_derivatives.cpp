#include "sim/curve_derivatives.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "model/model.hpp"
#include "sim/case_keys.hpp"
#include "sim/solver_factory.hpp"

namespace afm::sim {
namespace {

/// A solver on the model at one perturbed value of a key; owns its model (solvers keep a
/// reference to theirs).
struct Perturbed {
  std::unique_ptr<model::Model> model;
  std::unique_ptr<path::EquilibriumSolver> solver;
};

Perturbed perturbed(const model::Case& c, const std::string& key, double value, const path::EquilibriumSolver& layout) {
  model::Case q = c;
  set_key(q, key, value);
  Perturbed p;
  p.model = std::make_unique<model::Model>(model::make_model(q));
  p.solver = make_solver_like(*p.model, q, layout);
  return p;
}

/// The key's natural size in SI, for a step from a value of 0.
double natural_scale(io::Dimension d, const model::Model& m) {
  switch (d) {
  case io::Dimension::Length: return m.scales.length;
  case io::Dimension::Pressure: return m.scales.pressure();
  case io::Dimension::Tension: return m.scales.tension;
  case io::Dimension::Energy: return m.scales.energy();
  case io::Dimension::Force: return m.scales.force();
  case io::Dimension::Dimensionless: return 1.0;
  }
  return 1.0;
}

struct Measured {
  double force, zcs; // SI
};

Measured measure(path::EquilibriumSolver& s, const model::Model& m, const Eigen::VectorXd& u) {
  const path::Observables o = s.observe(u);
  return {o.force * m.scales.force(), o.z_cs * m.scales.length};
}

[[noreturn]] void fail_at(std::size_t i, double delta_c_m, const std::string& what) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "parameter derivatives: at point %zu (Delta_C = %.4g m): ", i, delta_c_m);
  throw std::runtime_error(buf + what);
}

} // namespace

bool derivatives_need_pole_to_pole(const model::Case& c, const std::vector<std::string>& keys) {
  const model::Model m = model::make_model(c);
  if (!m.symmetric()) return false;
  for (const auto& k : keys)
    if (k.starts_with("cantilever.") || k.starts_with("substrate.")) return true;
  return false;
}

CurveDerivatives curve_derivatives(const model::Case& c, path::EquilibriumSolver& solver, const path::ForceCurve& curve,
                                   const std::vector<std::string>& keys, const DerivativeSettings& set) {
  CurveDerivatives out;
  const model::Model m = model::make_model(c);
  const std::size_t K = keys.size(), N = curve.points.size();
  std::vector<Perturbed> plus(K), minus(K);
  std::vector<double> step(K);
  std::vector<bool> central(K);
  for (std::size_t k = 0; k < K; ++k) {
    const CaseKey& key = find_key(keys[k]);
    const double p = get_key(c, keys[k]);
    double h = set.relative_step * (p != 0 ? std::abs(p) : natural_scale(key.dimension, m));
    if (key.sign == Sign::PoissonRange && p + h > 0.5) h = -h; // one-sided downward at nu = 0.5
    central[k] = !(key.sign == Sign::NonNegative && p - std::abs(h) < 0) && !(key.sign == Sign::PoissonRange);
    step[k] = h;
    plus[k] = perturbed(c, keys[k], p + h, solver);
    if (central[k]) minus[k] = perturbed(c, keys[k], p - h, solver);
    out.keys.push_back(keys[k]);
  }
  out.dforce.assign(K, std::vector<double>(N, 0.0));
  out.dzero.assign(K, 0.0);
  if (N == 0) return out;

  // Per point: dF/dp at fixed z_cs and dF/dz at fixed p.
  std::vector<std::vector<double>> dF_dp_z(K, std::vector<double>(N));
  std::vector<double> dF_dz(N);
  for (std::size_t i = 0; i < N; ++i) {
    const path::CurvePoint& pt = curve.points[i];
    const double delta_si = pt.delta_c * m.scales.length;
    const path::Control ctl{pt.control, solver.control_value(pt.control, pt.u), {}, {}};
    const auto lin = solver.linearise(ctl, pt.u);
    if (!lin) fail_at(i, delta_si, "the Jacobian of the " + solver.name() + " equations cannot be evaluated");
    Eigen::VectorXd R0, Rc;
    const double hc = 1e-6 * std::max(1.0, std::abs(ctl.value));
    path::Control moved = ctl;
    moved.value += hc;
    if (!solver.residual_at(ctl, pt.u, R0) || !solver.residual_at(moved, pt.u, Rc))
      fail_at(i, delta_si, "the residual cannot be evaluated");
    // R is linear in the control value: dR/dc = (R(c + hc) - R(c)) / hc exactly.
    const Eigen::VectorXd du_c = lin->solve(-(Rc - R0) / hc);
    const double t = 1e-5 / std::max(1e-300, du_c.cwiseAbs().maxCoeff()) * std::max(1.0, pt.u.cwiseAbs().maxCoeff());
    const Measured cp = measure(solver, m, pt.u + t * du_c), cm = measure(solver, m, pt.u - t * du_c);
    const double F_c = (cp.force - cm.force) / (2 * t), z_c = (cp.zcs - cm.zcs) / (2 * t);
    if (!(std::abs(z_c) > 0)) fail_at(i, delta_si, "the cantilever does not move with the control (dz_cs/dc = 0)");
    dF_dz[i] = F_c / z_c;
    const Measured base = measure(solver, m, pt.u);
    for (std::size_t k = 0; k < K; ++k) {
      Eigen::VectorXd Rp, Rm = R0;
      if (!plus[k].solver->residual_at(ctl, pt.u, Rp) || (central[k] && !minus[k].solver->residual_at(ctl, pt.u, Rm)))
        fail_at(i, delta_si, "the residual of the model with " + keys[k] + " perturbed cannot be evaluated");
      const double h = step[k];
      const Eigen::VectorXd dR = central[k] ? Eigen::VectorXd((Rp - Rm) / (2 * h)) : Eigen::VectorXd((Rp - R0) / h);
      const Eigen::VectorXd du_p = lin->solve(-dR);
      const Measured mp = measure(*plus[k].solver, *plus[k].model, pt.u + h * du_p);
      const Measured mm = central[k] ? measure(*minus[k].solver, *minus[k].model, pt.u - h * du_p) : base;
      const double div = central[k] ? 2 * h : h;
      const double F_p = (mp.force - mm.force) / div, z_p = (mp.zcs - mm.zcs) / div;
      dF_dp_z[k][i] = F_p - F_c * z_p / z_c;
      if (!std::isfinite(dF_dp_z[k][i])) fail_at(i, delta_si, "the derivative with respect to " + keys[k] + " is not finite");
    }
  }
  // Delta_C counts from the zero-force point (the first point of the contact branch).
  if (!(std::abs(dF_dz[0]) > 0)) fail_at(0, 0.0, "the force does not change with the cantilever position at F = 0");
  for (std::size_t k = 0; k < K; ++k) {
    out.dzero[k] = -dF_dp_z[k][0] / dF_dz[0];
    for (std::size_t i = 0; i < N; ++i) out.dforce[k][i] = dF_dp_z[k][i] + dF_dz[i] * out.dzero[k];
  }
  return out;
}

} // namespace afm::sim
