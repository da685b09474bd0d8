#include "shooting/shell_system.hpp"

#include <algorithm>
#include <cmath>

namespace afm::shooting {

int ShellSystem::rhs_jacobian(double s, const double* y, double* ydot, double* J, double* Jp) const {
  using D = Dual<N_STATES + N_PARAMS>;
  D yd[N_STATES], dy[N_STATES];
  for (int i = 0; i < N_STATES; ++i) yd[i] = D::variable(y[i], i);
  const D p = D::variable(p_, N_STATES + P_OVER);
  const D zcs = D::variable(zcs_, N_STATES + ZCS);
  if (int st = shell_rhs<D>(m_, s, yd, p, zcs, dy)) return st;
  for (int i = 0; i < N_STATES; ++i) {
    if (ydot) ydot[i] = dy[i].v;
    for (int j = 0; j < N_STATES; ++j) J[i + N_STATES * j] = dy[i].d[j];
    for (int k = 0; k < N_PARAMS; ++k) Jp[i + N_STATES * k] = dy[i].d[N_STATES + k];
  }
  return 0;
}

int meridian_point(const model::Model& m, double s0, const double* y, double zcs, observe::MeridianPoint& p) {
  Closure<double> c;
  if (int st = close_state<double>(m, s0, y, zcs, c)) return st;
  p.s0 = s0;
  p.r = y[R];
  p.z = y[Z];
  p.psi = y[PSI];
  p.n_r = std::sin(y[PSI]);
  p.n_z = std::cos(y[PSI]);
  p.lam_s = c.lam_s;
  p.lam_phi = c.lam_phi;
  p.K_s = c.Ks;
  p.K_phi = c.Kphi;
  p.kappa_s = (1.0 + c.Ks) / c.lam_s; // psi' / lambda_s
  p.kappa_phi = p.n_r / p.r;
  p.tau_s = c.tau_s;
  p.tau_phi = c.tau_phi;
  p.m_s = y[MOM] / std::sin(s0);
  p.m_phi = m.bending.moment_phi(c.Ks, c.Kphi);
  return 0;
}

int ShellSystem::integrands(double s, const double* y, double* q) const {
  observe::MeridianPoint p;
  if (int st = meridian_point(m_, s, y, zcs_, p)) return st;
  observe::Densities d;
  if (!observe::densities(m_, p, zcs_, d)) return 1;
  std::copy(d.begin(), d.end(), q);
  return 0;
}

} // namespace afm::shooting
