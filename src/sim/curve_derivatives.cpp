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
  /// z_cs^ moves by this (the tip's apex offset changes with tip_radius or radius), so that the
  /// perturbed model sees the same apex position: a sphere's z_cs is its centre.
  double shift = 0;
  Eigen::VectorXd at(const Eigen::VectorXd& u) const {
    Eigen::VectorXd v = u;
    solver->shift_cantilever(v, shift);
    return v;
  }
  path::Control control(path::Control c) const {
    if (c.kind == path::ControlKind::CantileverPosition) c.value += shift;
    return c;
  }
};

Perturbed perturbed(const model::Case& c, const model::Model& base, const std::string& key, double value,
                    const path::EquilibriumSolver& layout) {
  model::Case q = c;
  set_key(q, key, value);
  Perturbed p;
  p.model = std::make_unique<model::Model>(model::make_model(q));
  p.solver = make_solver_like(*p.model, q, layout);
  p.shift = p.model->cantilever.apex_offset() - base.cantilever.apex_offset();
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

/// F and the height of the cantilever's apex (its lowest point), SI: Delta_C is a difference of
/// apex heights (z_cs differs from it by a tip's offset, which a key may change).
struct Measured {
  double force, zcs;
};

Measured measure(path::EquilibriumSolver& s, const model::Model& m, const Eigen::VectorXd& u, const std::string& what) {
  try {
    const path::Observables o = s.observe(u);
    return {o.force * m.scales.force(), (o.z_cs - m.cantilever.apex_offset()) * m.scales.length};
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("observing " + what + ": " + e.what());
  }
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
    const auto allowed = [&](double v) { return broken_rule(key.sign, v) == nullptr; };
    central[k] = allowed(p - h) && allowed(p + h);
    if (!central[k] && !allowed(p + 2 * h)) h = -h; // one-sided, on the side that is allowed (nu = 0.5)
    step[k] = h;
    // central: p + h and p - h; one-sided (second order): p + h and p + 2h
    plus[k] = perturbed(c, m, keys[k], p + h, solver);
    minus[k] = perturbed(c, m, keys[k], central[k] ? p - h : p + 2 * h, solver);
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
    try {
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
    const Measured cp = measure(solver, m, pt.u + t * du_c, "the state moved along the control"),
                   cm = measure(solver, m, pt.u - t * du_c, "the state moved along the control");
    const double F_c = (cp.force - cm.force) / (2 * t), z_c = (cp.zcs - cm.zcs) / (2 * t);
    if (!(std::abs(z_c) > 0)) fail_at(i, delta_si, "the cantilever does not move with the control (dz_cs/dc = 0)");
    dF_dz[i] = F_c / z_c;
    const Measured base = measure(solver, m, pt.u, "the solution");
    for (std::size_t k = 0; k < K; ++k) {
      // Rp at p + h; Rq at p - h (central) or p + 2h (one-sided, second order:
      // f' = (-3 f(p) + 4 f(p + h) - f(p + 2h)) / 2h).
      Eigen::VectorXd Rp, Rq;
      const Perturbed &P = plus[k], &Q = minus[k];
      if (!P.solver->residual_at(P.control(ctl), P.at(pt.u), Rp) || !Q.solver->residual_at(Q.control(ctl), Q.at(pt.u), Rq))
        fail_at(i, delta_si, "the residual of the model with " + keys[k] + " perturbed cannot be evaluated");
      const double h = step[k];
      const Eigen::VectorXd dR = central[k] ? Eigen::VectorXd((Rp - Rq) / (2 * h))
                                            : Eigen::VectorXd((-3 * R0 + 4 * Rp - Rq) / (2 * h));
      const Eigen::VectorXd du_p = lin->solve(-dR);
      const Measured mp = measure(*P.solver, *P.model, P.at(pt.u + h * du_p), "the state perturbed in " + keys[k]);
      const Measured mq = measure(*Q.solver, *Q.model, Q.at(pt.u + (central[k] ? -h : 2 * h) * du_p),
                                  "the state perturbed in " + keys[k]);
      const double F_p = central[k] ? (mp.force - mq.force) / (2 * h) : (-3 * base.force + 4 * mp.force - mq.force) / (2 * h);
      const double z_p = central[k] ? (mp.zcs - mq.zcs) / (2 * h) : (-3 * base.zcs + 4 * mp.zcs - mq.zcs) / (2 * h);
      dF_dp_z[k][i] = F_p - F_c * z_p / z_c;
      if (!std::isfinite(dF_dp_z[k][i])) fail_at(i, delta_si, "the derivative with respect to " + keys[k] + " is not finite");
    }
    } catch (const std::runtime_error& e) {
      if (std::string(e.what()).starts_with("parameter derivatives:")) throw;
      fail_at(i, delta_si, e.what());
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
