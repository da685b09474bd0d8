#include "fem/fem_solver.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <cstdio>

#include "fem/hyper_dual.hpp"
#include "model/dual.hpp"

namespace afm::fem {
namespace {

std::string sci(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", x);
  return b;
}

using SpMat = Eigen::SparseMatrix<double>;
constexpr double kFloorFactor = 100.0; ///< residual floor in units of eps |J| |x|
constexpr double kNearFloor = 30.0;    ///< "near the floor": within this factor of it
using Trip = Eigen::Triplet<double>;
constexpr double kPi = M_PI;

// Point variables of the energy density: position, first and second s0-derivatives, and the
// two global unknowns. The density depends on the coefficients only through these.
enum PointVar { PR = 0, PZ, PR1, PZ1, PR2, PZ2, PZCS, PP, N_PV };

inline double val(double x) { return x; }
template <int N> double val(const Dual<N>& x) { return x.v; }
template <int N> double val(const HyperDual<N>& x) { return x.v; }

/// Kinematics and the core's energies at one point of the meridian (docs/formulation.md s. 2):
/// lambda_s = |x'|, lambda_phi = r / sin s0, (cos psi, -sin psi) = x' / lambda_s,
/// psi' = (z' r'' - r' z'') / lambda_s^2, K_s = lambda_s kappa_s - 1 = psi' - 1,
/// K_phi = lambda_phi kappa_phi - 1 = sin psi / sin s0 - 1 (no division by r: regular at the
/// poles, where the quadrature points never sit).
template <class T>
struct Fields {
  T ls, lphi, spsi, cpsi, dpsi, Ks, Kphi, W, Wb, wc, wc_r, wc_z, ws, ws_r, ws_z;
};

template <class T>
bool fields(const model::Model& m, double s0, const T* q, const T& zcs, Fields<T>& f) {
  using std::sqrt;
  const double sn = std::sin(s0);
  const T l2 = q[PR1] * q[PR1] + q[PZ1] * q[PZ1];
  if (!(val(l2) > 0.0) || !(val(q[PR]) > 0.0) || !(sn > 0.0)) return false;
  f.ls = sqrt(l2);
  f.lphi = q[PR] / sn;
  f.cpsi = q[PR1] / f.ls;
  f.spsi = -q[PZ1] / f.ls;
  f.dpsi = (q[PZ1] * q[PR2] - q[PR1] * q[PZ2]) / l2;
  f.Ks = f.dpsi - 1.0;
  f.Kphi = f.spsi / sn - 1.0;
  f.W = m.law.energy(f.ls, f.lphi);
  f.Wb = m.bending.energy(f.Ks, f.Kphi);
  return m.cantilever.interaction(q[PR], q[PZ], zcs, f.wc, f.wc_r, f.wc_z) &&
         m.substrate.interaction(q[PR], q[PZ], T(0.0), f.ws, f.ws_r, f.ws_z);
}

/// The part of the density that carries the constitutive laws and the potentials. For the
/// second-order type the core's functions are evaluated on their own few arguments
/// (HyperDual<2> for W(lambda_s, lambda_phi) and W_b(K_s, K_phi), HyperDual<1> for w(delta))
/// and composed by the chain rule; for the other types they are called directly.
template <class T>
bool energies(const model::Model& m, double s0, const T* q, T& ls, T& W, T& Wb, T& w) {
  using std::sqrt;
  const double sn = std::sin(s0);
  const T l2 = q[PR1] * q[PR1] + q[PZ1] * q[PZ1];
  if (!(val(l2) > 0.0) || !(val(q[PR]) > 0.0) || !(sn > 0.0)) return false;
  ls = sqrt(l2);
  const T lphi = q[PR] / sn;
  const T Ks = (q[PZ1] * q[PR2] - q[PR1] * q[PZ2]) / l2 - 1.0;
  const T Kphi = -q[PZ1] / (ls * sn) - 1.0;
  T dc, dcr, dcz, ds, dsr, dsz;
  if (!m.cantilever.gap(q[PR], q[PZ], q[PZCS], dc, dcr, dcz)) return false;
  m.substrate.gap(q[PR], q[PZ], T(0.0), ds, dsr, dsz);
  if constexpr (is_hyper_dual<T>::value) {
    using H2 = HyperDual<2>;
    using H1 = HyperDual<1>;
    W = compose<T::kN, 2>(m.law.energy(H2::variable(ls.v, 0), H2::variable(lphi.v, 1)), {&ls, &lphi});
    Wb = compose<T::kN, 2>(m.bending.energy(H2::variable(Ks.v, 0), H2::variable(Kphi.v, 1)), {&Ks, &Kphi});
    w = compose<T::kN, 1>(m.cantilever.potential.energy(H1::variable(dc.v, 0)), {&dc}) +
        compose<T::kN, 1>(m.substrate.potential.energy(H1::variable(ds.v, 0)), {&ds});
  } else {
    W = m.law.energy(ls, lphi);
    Wb = m.bending.energy(Ks, Kphi);
    w = m.cantilever.potential.energy(dc) + m.substrate.potential.energy(ds);
  }
  return true;
}

/// Density of L = U_T - p V per ds0 (whole circle): 2 pi {sin s0 (W + W_b) + r lambda_s g}
/// + p pi r^2 z'  (V = -pi int r^2 z' ds0).
template <class T>
bool density(const model::Model& m, double s0, const T* q, T& e) {
  T ls, W, Wb, w;
  if (!energies(m, s0, q, ls, W, Wb, w)) return false;
  const double sn = std::sin(s0);
  e = 2.0 * kPi * (sn * (W + Wb) + q[PR] * ls * (m.gamma + w)) + kPi * q[PP] * q[PR] * q[PR] * q[PZ1];
  return true;
}

} // namespace

FemSolver::FemSolver(const model::Model& m, FemSettings s)
    : m_(m), set_(std::move(s)), basis_([&] {
        if (!set_.breaks.empty()) return set_.breaks;
        if (!set_.graded) {
          std::vector<double> x;
          const int E = std::max(4, set_.elements);
          for (int i = 0; i <= E; ++i) x.push_back(static_cast<double>(i) / E);
          return x;
        }
        GradingRequest g;
        g.elements = set_.elements;
        g.kb = m.bending.kb;
        g.dA = m.cantilever.potential.kind == model::PotentialKind::AttractiveRepulsive ? m.cantilever.potential.dA : 0.0;
        g.max_pole_deformation = set_.max_pole_deformation;
        g.ratio = set_.grading_ratio;
        return graded_breaks(g);
      }()),
      gauss_(gauss_legendre(set_.gauss_points)) {
  if (basis_.elements() < 4) throw std::invalid_argument("the FEM needs at least 4 elements");
  const int n = basis_.size();
  map_[0].assign(static_cast<size_t>(n), Dof{});
  map_[1].assign(static_cast<size_t>(n), Dof{});
  // Free coefficients, interleaved (r_j, z_j): r_0 = r_{n-1} = 0 (11c); r_2, r_{n-3} follow
  // from r_xixi = 0 (11a); z_1 = z_0, z_{n-2} = z_{n-1} from z_xi = 0 (11b).
  int k = 0;
  for (int j = 0; j < n; ++j) {
    if (j != 0 && j != 2 && j != n - 3 && j != n - 1) map_[0][static_cast<size_t>(j)] = {k++, 1.0};
    if (j != 1 && j != n - 2) map_[1][static_cast<size_t>(j)] = {k++, 1.0};
  }
  n_free_ = k;
  double b0[3][4], b1[3][4];
  basis_.eval(0, 0.0, b0);
  basis_.eval(basis_.elements() - 1, 1.0, b1);
  map_[0][2] = {map_[0][1].index, -b0[2][1] / b0[2][2]};
  map_[0][static_cast<size_t>(n - 3)] = {map_[0][static_cast<size_t>(n - 2)].index, -b1[2][2] / b1[2][1]};
  map_[1][1] = map_[1][0];
  map_[1][static_cast<size_t>(n - 2)] = map_[1][static_cast<size_t>(n - 1)];

  // Without any wall potential the shell is free to translate: one z-equation (redundant,
  // the z-rows then sum to zero identically) is replaced by z(xi = 1/2) = (z_cs - offset) / 2.
  if (m_.cantilever.potential.kind == model::PotentialKind::None &&
      m_.substrate.potential.kind == model::PotentialKind::None) {
    gauge_dof_ = map_[1][static_cast<size_t>(n / 2)].index;
    const int e = basis_.element_of(0.5);
    double b[3][4];
    basis_.eval(e, 0.5, b);
    for (int i = 0; i < 4; ++i) {
      const Dof& d = map_[1][static_cast<size_t>(e + i)];
      gauge_row_.push_back({d.index, d.factor * b[0][i]});
    }
  }
  tension_scale_ = std::clamp(1e-2 * std::sqrt(m_.bending.kb), 1e-7, 1e-2);

  // The unit sphere (r = sin s0, z = cos s0), centred at z = 0.
  unit_sphere_ = fit([](double s0) { return std::pair<double, double>{std::sin(s0), std::cos(s0)}; }, 0.0, 0.0)
                     .head(n_free_);
}

Eigen::VectorXd FemSolver::fit(const std::function<std::pair<double, double>(double)>& rz, double p, double zcs) const {
  // Least squares at the quadrature points, in the space that satisfies the pole conditions.
  std::vector<Trip> t;
  std::vector<double> y;
  int row = 0;
  const auto& x = basis_.breaks();
  for (int e = 0; e < basis_.elements(); ++e)
    for (size_t g = 0; g < gauss_.x.size(); ++g) {
      const double xi = x[static_cast<size_t>(e)] + (x[static_cast<size_t>(e) + 1] - x[static_cast<size_t>(e)]) * gauss_.x[g];
      double b[3][4];
      basis_.eval(e, xi, b);
      const auto [r, z] = rz(kPi * xi);
      for (int c = 0; c < 2; ++c) {
        for (int i = 0; i < 4; ++i) {
          const Dof& d = map_[c][static_cast<size_t>(e + i)];
          if (d.index >= 0) t.emplace_back(row, d.index, d.factor * b[0][i]);
        }
        y.push_back(c == 0 ? r : z);
        ++row;
      }
    }
  SpMat A(row, n_free_);
  A.setFromTriplets(t.begin(), t.end());
  const Eigen::Map<Eigen::VectorXd> Y(y.data(), static_cast<Eigen::Index>(y.size()));
  Eigen::SimplicialLDLT<SpMat> ldlt;
  const SpMat AtA = A.transpose() * A;
  ldlt.compute(AtA);
  Eigen::VectorXd u(n_unknowns());
  u.head(n_free_) = ldlt.solve(A.transpose() * Y);
  u(index_p()) = p;
  u(index_zcs()) = zcs;
  return u;
}

Eigen::VectorXd FemSolver::transfer(const FemSolver& from, const Eigen::VectorXd& u) const {
  return fit([&](double s0) {
    const Point q = from.point(u, s0);
    return std::pair<double, double>{q.r, q.z};
  }, u(from.index_p()), u(from.index_zcs()));
}

double FemSolver::wall_offset() const {
  return m_.cantilever.apex_offset();
}

Eigen::VectorXd FemSolver::sphere_guess(const path::Control& c) const {
  // The rest sphere with equal gaps to both walls (the shooting solver's placement).
  const double off = wall_offset();
  double zcs = c.value;
  if (c.kind == path::ControlKind::PoleGap) zcs = 2.0 + 2.0 * c.value + off;
  if (c.kind == path::ControlKind::PoleHeight) zcs = 2.0 * c.value - 2.0 + off;
  if (c.kind == path::ControlKind::SouthPoleHeight) zcs = 2.0 + 2.0 * c.value + off;
  if (c.kind == path::ControlKind::Arclength) return c.origin;
  const double gap = 0.5 * (zcs - off - 2.0);
  const double zc = gap + 1.0; // centre height
  Eigen::VectorXd u(n_unknowns());
  u.head(n_free_) = unit_sphere_;
  for (const Dof& d : map_[1])
    if (d.index >= 0) u(d.index) = unit_sphere_(d.index) + zc;
  u(index_p()) = 2.0 * (m_.gamma + m_.unloaded_tension()); // Laplace
  u(index_zcs()) = zcs;
  return u;
}

FemSolver::Point FemSolver::point(const Eigen::VectorXd& u, double s0) const {
  const double xi = std::clamp(s0 / kPi, 0.0, 1.0);
  const int e = basis_.element_of(xi);
  double b[3][4];
  basis_.eval(e, xi, b);
  Point p{s0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    const double cr = coefficient(u, 0, e + i), cz = coefficient(u, 1, e + i);
    p.r += b[0][i] * cr;
    p.z += b[0][i] * cz;
    p.r1 += b[1][i] * cr / kPi;
    p.z1 += b[1][i] * cz / kPi;
    p.r2 += b[2][i] * cr / (kPi * kPi);
    p.z2 += b[2][i] * cz / (kPi * kPi);
  }
  return p;
}

bool FemSolver::lagrangian(const Eigen::VectorXd& u, double& L, Eigen::VectorXd* grad, SpMat* hess) const {
  const int N = n_unknowns();
  L = 0.0;
  if (grad) grad->setZero(N);
  std::vector<Trip> trip;
  if (hess) trip.reserve(static_cast<size_t>(basis_.elements()) * 100);
  const auto& x = basis_.breaks();
  const double p = u(index_p()), zcs = u(index_zcs());
  using HD = HyperDual<N_PV>;
  using D1 = Dual<N_PV>;
  Eigen::Matrix<double, N_PV, 10> B;
  Eigen::Matrix<double, 10, 10> He;
  Eigen::Matrix<double, 10, 1> ge;
  Eigen::Matrix<double, N_PV, N_PV> Hp;
  Eigen::Matrix<double, N_PV, 1> gp;
  for (int e = 0; e < basis_.elements(); ++e) {
    double cr[4], cz[4];
    for (int i = 0; i < 4; ++i) {
      cr[i] = coefficient(u, 0, e + i);
      cz[i] = coefficient(u, 1, e + i);
    }
    const double xa = x[static_cast<size_t>(e)], hx = x[static_cast<size_t>(e) + 1] - xa;
    He.setZero();
    ge.setZero();
    for (size_t g = 0; g < gauss_.x.size(); ++g) {
      const double xi = xa + hx * gauss_.x[g], s0 = kPi * xi, w = gauss_.w[g] * hx * kPi;
      double b[3][4];
      basis_.eval(e, xi, b);
      double q[N_PV] = {0, 0, 0, 0, 0, 0, zcs, p};
      B.setZero();
      for (int i = 0; i < 4; ++i) {
        q[PR] += b[0][i] * cr[i];
        q[PZ] += b[0][i] * cz[i];
        q[PR1] += b[1][i] * cr[i] / kPi;
        q[PZ1] += b[1][i] * cz[i] / kPi;
        q[PR2] += b[2][i] * cr[i] / (kPi * kPi);
        q[PZ2] += b[2][i] * cz[i] / (kPi * kPi);
        B(PR, i) = b[0][i];
        B(PR1, i) = b[1][i] / kPi;
        B(PR2, i) = b[2][i] / (kPi * kPi);
        B(PZ, 4 + i) = b[0][i];
        B(PZ1, 4 + i) = b[1][i] / kPi;
        B(PZ2, 4 + i) = b[2][i] / (kPi * kPi);
      }
      B(PP, 8) = 1.0;
      B(PZCS, 9) = 1.0;
      if (hess) {
        HD qd[N_PV], ed;
        for (int v = 0; v < N_PV; ++v) qd[v] = HD::variable(q[v], v);
        if (!density(m_, s0, qd, ed)) return false;
        L += w * ed.v;
        for (int i = 0; i < N_PV; ++i) {
          gp(i) = ed.g[static_cast<size_t>(i)];
          for (int j = 0; j < N_PV; ++j) Hp(i, j) = ed.hess(i, j);
        }
        He.noalias() += w * (B.transpose() * Hp * B);
        ge.noalias() += w * (B.transpose() * gp);
      } else if (grad) {
        D1 qd[N_PV], ed;
        for (int v = 0; v < N_PV; ++v) qd[v] = D1::variable(q[v], v);
        if (!density(m_, s0, qd, ed)) return false;
        L += w * ed.v;
        for (int i = 0; i < N_PV; ++i) gp(i) = ed.d[static_cast<size_t>(i)];
        ge.noalias() += w * (B.transpose() * gp);
      } else {
        double ed;
        if (!density(m_, s0, q, ed)) return false;
        L += w * ed;
      }
    }
    if (!grad && !hess) continue;
    // scatter: local 0..3 r-coefficients, 4..7 z-coefficients, 8 p, 9 z_cs
    int gi[10];
    double gf[10];
    for (int i = 0; i < 4; ++i) {
      const Dof& dr = map_[0][static_cast<size_t>(e + i)];
      const Dof& dz = map_[1][static_cast<size_t>(e + i)];
      gi[i] = dr.index; gf[i] = dr.factor;
      gi[4 + i] = dz.index; gf[4 + i] = dz.factor;
    }
    gi[8] = static_cast<int>(index_p()); gf[8] = 1.0;
    gi[9] = static_cast<int>(index_zcs()); gf[9] = 1.0;
    if (grad)
      for (int i = 0; i < 10; ++i)
        if (gi[i] >= 0) (*grad)(gi[i]) += gf[i] * ge(i);
    if (hess)
      for (int i = 0; i < 10; ++i) {
        if (gi[i] < 0) continue;
        for (int j = 0; j < 10; ++j)
          if (gi[j] >= 0) trip.emplace_back(gi[i], gi[j], gf[i] * gf[j] * He(i, j));
      }
  }
  if (hess) {
    hess->resize(N, N);
    hess->setFromTriplets(trip.begin(), trip.end());
  }
  return true;
}

bool FemSolver::residual(const path::Control& c, const Eigen::VectorXd& u, Eigen::VectorXd& F, SpMat* J) const {
  const int N = n_unknowns();
  const Eigen::Index P = index_p(), Z = index_zcs();
  double L = 0.0;
  Eigen::VectorXd g;
  SpMat H;
  if (!lagrangian(u, L, &g, J ? &H : nullptr)) return false;
  F = g;
  const double V = -g(P); // dL/dp = -V
  const bool liquid = m_.fluid.incompressible();
  F(P) = liquid ? m_.fluid.volume_condition(V, u(P)) : u(P) - m_.fluid.overpressure(V);
  const double zp = coefficient(u, 1, 0);
  double gap_d[2] = {0.0, 0.0};
  switch (c.kind) {
    case path::ControlKind::CantileverPosition: F(Z) = u(Z) - c.value; break;
    case path::ControlKind::PoleHeight: F(Z) = zp - c.value; break;
    case path::ControlKind::SouthPoleHeight: F(Z) = coefficient(u, 1, static_cast<int>(map_[1].size()) - 1) - c.value; break;
    case path::ControlKind::Arclength: // unit weights: coefficients and z_cs are all lengths ~ R0
      F(Z) = c.direction.normalized().dot(u - c.origin);
      break;
    case path::ControlKind::PoleGap: {
      using D = Dual<2>;
      D delta, dr, dz;
      m_.cantilever.gap(D(0.0), D::variable(zp, 0), D::variable(u(Z), 1), delta, dr, dz);
      F(Z) = delta.v - c.value;
      gap_d[0] = delta.d[0];
      gap_d[1] = delta.d[1];
      break;
    }
  }
  if (gauge_dof_ >= 0) {
    double z_half = 0.0;
    for (const Dof& d : gauge_row_) z_half += d.factor * u(d.index);
    F(gauge_dof_) = z_half - 0.5 * (u(Z) - wall_offset());
  }
  if (!J) return true;
  std::vector<Trip> t;
  t.reserve(static_cast<size_t>(H.nonZeros()) + 16);
  const double dpdV = liquid ? 0.0 : m_.fluid.doverpressure_dV(V);
  for (int k = 0; k < H.outerSize(); ++k)
    for (SpMat::InnerIterator it(H, k); it; ++it) {
      const auto i = it.row(), j = it.col();
      if (i == Z || i == gauge_dof_) continue;
      if (i == P) {
        if (j >= P) continue;
        // dV/da = -H(P, a)
        t.emplace_back(i, j, liquid ? -it.value() : dpdV * it.value());
        continue;
      }
      t.emplace_back(i, j, it.value());
    }
  if (!liquid) t.emplace_back(P, P, 1.0);
  else if (m_.fluid.drainage != 0.0) t.emplace_back(P, P, m_.fluid.dvolume_condition_dp());
  const int zp_index = map_[1][0].index;
  switch (c.kind) {
    case path::ControlKind::CantileverPosition: t.emplace_back(Z, Z, 1.0); break;
    case path::ControlKind::PoleHeight: t.emplace_back(Z, zp_index, 1.0); break;
    case path::ControlKind::SouthPoleHeight: t.emplace_back(Z, map_[1].back().index, map_[1].back().factor); break;
    case path::ControlKind::Arclength: {
      const Eigen::VectorXd w = c.direction.normalized();
      for (Eigen::Index j = 0; j < w.size(); ++j)
        if (w(j) != 0.0) t.emplace_back(Z, j, w(j));
      break;
    }
    case path::ControlKind::PoleGap:
      t.emplace_back(Z, zp_index, gap_d[0]);
      t.emplace_back(Z, Z, gap_d[1]);
      break;
  }
  if (gauge_dof_ >= 0) {
    for (const Dof& d : gauge_row_) t.emplace_back(gauge_dof_, d.index, d.factor);
    t.emplace_back(gauge_dof_, Z, -0.5);
  }
  J->resize(N, N);
  J->setFromTriplets(t.begin(), t.end());
  return true;
}

Eigen::VectorXd FemSolver::row_scales() const {
  // Residual rows in tension units: the dof rows already are (force per radian ~ tension x
  // length, lengths ~ 1); the gas law is a pressure; volume, control and gauge rows are scaled
  // by the tension scale so that none dominates the merit function.
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n_unknowns());
  if (m_.fluid.incompressible()) d(index_p()) = tension_scale_;
  d(index_zcs()) = tension_scale_;
  if (gauge_dof_ >= 0) d(gauge_dof_) = tension_scale_;
  return d;
}

path::SolveSummary FemSolver::solve(const path::Control& c, Eigen::VectorXd& u) {
  path::SolveSummary sum;
  if (u.size() != n_unknowns()) {
    sum.message = "fem: the guess has the wrong size";
    return sum;
  }
  if (c.kind == path::ControlKind::Arclength &&
      (c.origin.size() != n_unknowns() || c.direction.size() != n_unknowns() || !(c.direction.norm() > 0.0))) {
    sum.message = "fem: arclength control needs an origin and a non-zero direction of " + std::to_string(n_unknowns()) +
                  " unknowns";
    return sum;
  }
  const Eigen::VectorXd D = row_scales();
  Eigen::VectorXd sigma = Eigen::VectorXd::Ones(n_unknowns());
  sigma(index_p()) = tension_scale_;
  const double ftol = set_.residual_tol * tension_scale_;
  Eigen::VectorXd x = u, F, Ft, xt;
  SpMat J;
  if (!residual(c, x, F, &J)) {
    sum.message = "fem: the starting shape leaves the physical domain (r <= 0 or lambda_s = 0)";
    return sum;
  }
  double f = F.cwiseProduct(D).norm();
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu;
  bool analysed = false;
  int stalled = 0;
  for (int it = 0; it < set_.max_iterations; ++it) {
    sum.iterations = it;
    sum.residual = F.cwiseProduct(D).lpNorm<Eigen::Infinity>();
    if (interrupted()) {
      sum.message = "fem: " + interrupt()->message();
      return sum;
    }
    // Each equation is resolved to ftol or to its roundoff floor, whichever is larger: the floor
    // of row i is ~ eps sum_j |J_ij| |x_j| (bending makes it grow like kb^ E^3: the second
    // derivatives of the splines are sums of O(E^2) terms that cancel to O(1)).
    // The fluid row is a difference of absolute pressures (gas) or volumes (liquid): its floor
    // is set by P_G ~ P0 and V ~ V0 themselves (and the volume's noise from the dof rows).
    const double eps = std::numeric_limits<double>::epsilon();
    Eigen::VectorXd floor = kFloorFactor * eps * (J.cwiseAbs() * x.cwiseAbs()).cwiseProduct(D);
    {
      const double V = model::FluidLaw::V0;
      const double fl = m_.fluid.incompressible()
                            ? V
                            : m_.fluid.P0 + std::abs(x(index_p())) + std::abs(m_.fluid.doverpressure_dV(V)) * V;
      floor(index_p()) = std::max(floor(index_p()), 10.0 * kFloorFactor * eps * fl * D(index_p()));
    }
    const double ratio = (F.cwiseProduct(D).cwiseAbs().cwiseQuotient(floor.cwiseMax(ftol))).maxCoeff();
    if (ratio <= 1.0) {
      sum.ok = true;
      sum.message = "converged (residual)";
      u = x;
      return sum;
    }
    // Within a small factor of the floor, Newton can only stagnate: a failed line search or
    // two steps without halving the residual mean the floor has been reached.
    const bool near_floor = ratio <= kNearFloor;
    if (near_floor && stalled >= 2) {
      sum.ok = true;
      sum.flags |= path::kSolveLoosened;
      sum.message = "converged (residual at its roundoff floor)";
      u = x;
      return sum;
    }
    if (!analysed) { lu.analyzePattern(J); analysed = true; }
    lu.factorize(J);
    if (lu.info() != Eigen::Success) {
      sum.message = "fem: singular Jacobian (" + lu.lastErrorMessage() + ")";
      return sum;
    }
    const Eigen::VectorXd dx = lu.solve(-F);
    if (!dx.allFinite()) {
      sum.message = "fem: non-finite Newton step";
      return sum;
    }
    // A Newton step below the step tolerance: the root is that close (quadratic convergence),
    // whatever the residual's roundoff floor (which grows with the stiffness ~ h^-4 of bending).
    if (dx.cwiseQuotient(sigma).lpNorm<Eigen::Infinity>() < set_.step_tol) {
      x += dx;
      if (residual(c, x, F, nullptr)) {
        sum.ok = true;
        sum.iterations = it + 1;
        sum.residual = F.cwiseProduct(D).lpNorm<Eigen::Infinity>();
        sum.message = "converged (step)";
        u = x;
        return sum;
      }
    }
    // Backtracking (Armijo on the scaled residual norm; the Newton step is a descent direction).
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
      xt = x + alpha * dx;
      if (!residual(c, xt, Ft, nullptr)) continue;
      const double ft = Ft.cwiseProduct(D).norm();
      if (std::isfinite(ft) && ft <= (1.0 - 1e-4 * alpha) * f) { accepted = true; break; }
    }
    if (!accepted) {
      if (near_floor) {
        sum.ok = true;
        sum.flags |= path::kSolveLoosened;
        sum.message = "converged (residual at its roundoff floor)";
        u = x;
        return sum;
      }
      sum.message = "fem: line search failed (residual " + sci(sum.residual) + ")";
      return sum;
    }
    x = xt;
    if (!residual(c, x, F, &J)) {
      sum.message = "fem: left the physical domain";
      return sum;
    }
    const double f_new = F.cwiseProduct(D).norm();
    stalled = f_new > 0.5 * f ? stalled + 1 : 0;
    f = f_new;
  }
  sum.message = "fem: no convergence in " + std::to_string(set_.max_iterations) + " Newton iterations (residual " +
                sci(sum.residual) + ")";
  return sum;
}

path::Observables FemSolver::observe(const Eigen::VectorXd& u) {
  path::Observables o;
  const double zcs = u(index_zcs());
  o.z_cs = zcs;
  o.z_pole = coefficient(u, 1, 0);
  o.overpressure = u(index_p());
  {
    double d, dr, dz;
    m_.cantilever.gap(0.0, o.z_pole, zcs, d, dr, dz);
    o.pole_gap = d;
  }
  const auto& x = basis_.breaks();
  double W = 0, Wb = 0, Wi = 0, area = 0, V = 0, Fc = 0, Fs = 0;
  for (int e = 0; e < basis_.elements(); ++e) {
    const double xa = x[static_cast<size_t>(e)], hx = x[static_cast<size_t>(e) + 1] - xa;
    for (size_t g = 0; g < gauss_.x.size(); ++g) {
      const double s0 = kPi * (xa + hx * gauss_.x[g]), w = gauss_.w[g] * hx * kPi;
      const Point pt = point(u, s0);
      const double q[N_PV] = {pt.r, pt.z, pt.r1, pt.z1, pt.r2, pt.z2, zcs, 0.0};
      Fields<double> f;
      if (!fields(m_, s0, q, zcs, f)) throw std::runtime_error("fem: the shape leaves the physical domain");
      const double sn = std::sin(s0), dA = 2.0 * kPi * pt.r * f.ls; // deformed area per ds0
      const double two_H = f.dpsi / f.ls + f.spsi / pt.r;          // kappa_s + kappa_phi
      W += w * 2.0 * kPi * sn * f.W;
      Wb += w * 2.0 * kPi * sn * f.Wb;
      Wi += w * dA * (f.wc + f.ws);
      area += w * dA;
      V += w * (-kPi * pt.r * pt.r * pt.z1);
      // eqn (6): traction (dw/dn + 2H w) n_z over the closed surface, n = (sin psi, cos psi)
      Fc += w * dA * ((f.wc_r * f.spsi + f.wc_z * f.cpsi) + two_H * f.wc) * f.cpsi;
      Fs += w * dA * ((f.ws_r * f.spsi + f.ws_z * f.cpsi) + two_H * f.ws) * f.cpsi;
    }
  }
  o.W_stretch = W;
  o.W_bend = Wb;
  o.W_int = Wi;
  o.W_surface = m_.gamma * area;
  o.volume = V;
  o.W_gas = m_.fluid.compression_energy(V);
  o.force = Fc;
  // The second way (the FEM has no equator cut): the force transmitted to the substrate, minus
  // the substrate's traction integrated over the whole shell. It equals the cantilever's force
  // through the discrete equilibrium (the z-translation mode of the residual), so the two agree
  // to solver tolerance plus the quadrature error of the traction identity.
  o.force_equator = -Fs;
  {
    const Point p0 = point(u, 0.0);
    o.pole_curvature = -p0.z2 / (p0.r1 * p0.r1); // kappa_s = psi'/lambda_s, psi' = -z''/r' at the pole
    const Point p1 = point(u, kPi);
    o.south_pole_curvature = p1.z2 / (p1.r1 * p1.r1); // r' = -lambda_s there
    o.south_pole_height = p1.z;
  }

  // Contact measures from samples along the whole meridian.
  const auto& pot = m_.cantilever.potential;
  o.min_gap = o.pole_gap;
  o.min_gap_r = 0.0;
  o.contact_radius = 0.0;
  const int ns = std::max(2, set_.samples_per_element);
  std::vector<double> rs, ds, pis;
  double max_pi = 0.0;
  for (int e = 0; e < basis_.elements(); ++e)
    for (int j = 1; j <= ns; ++j) {
      const double s0 = kPi * (x[static_cast<size_t>(e)] + (x[static_cast<size_t>(e) + 1] - x[static_cast<size_t>(e)]) * j / ns);
      const Point pt = point(u, s0);
      double d, dr, dz;
      m_.cantilever.gap(pt.r, pt.z, zcs, d, dr, dz);
      const double ls = std::hypot(pt.r1, pt.z1);
      const double spsi = ls > 0 ? -pt.z1 / ls : 0.0, cpsi = ls > 0 ? pt.r1 / ls : 1.0;
      if (d < o.min_gap) { o.min_gap = d; o.min_gap_r = pt.r; }
      const double pi_c = pot.slope(d) * (dr * spsi + dz * cpsi);
      rs.push_back(pt.r);
      ds.push_back(d);
      pis.push_back(pi_c);
      max_pi = std::max(max_pi, pi_c);
    }
  const double range = pot.kind == model::PotentialKind::AttractiveRepulsive ? pot.dA : o.min_gap;
  for (size_t i = 0; i < rs.size(); ++i) {
    const bool in_contact = pot.kind == model::PotentialKind::AttractiveRepulsive ? ds[i] < pot.dA : pis[i] > 1e-3 * max_pi;
    if (in_contact) o.contact_radius = std::max(o.contact_radius, rs[i]);
  }
  o.ring_contact = o.min_gap_r > 0.0 && (o.pole_gap - o.min_gap) > range;
  return o;
}

path::Profile FemSolver::profile(const Eigen::VectorXd& u) {
  path::Profile pr;
  const double zcs = u(index_zcs());
  const auto& x = basis_.breaks();
  const int ns = std::max(2, set_.samples_per_element);
  std::vector<double> s;
  s.push_back(0.0);
  for (int e = 0; e < basis_.elements(); ++e)
    for (int j = 1; j <= ns; ++j)
      s.push_back(kPi * (x[static_cast<size_t>(e)] + (x[static_cast<size_t>(e) + 1] - x[static_cast<size_t>(e)]) * j / ns));
  s.back() = kPi;
  for (double s0 : s) {
    const Point pt = point(u, s0);
    const bool pole = s0 <= 0.0 || s0 >= kPi;
    const double ls = std::hypot(pt.r1, pt.z1);
    const double lphi = pole ? ls : pt.r / std::sin(s0);
    double spsi = -pt.z1 / ls, cpsi = pt.r1 / ls;
    if (pole) { spsi = 0.0; cpsi = s0 <= 0.0 ? 1.0 : -1.0; }
    double d, dr, dz;
    m_.cantilever.gap(pole ? 0.0 : pt.r, pt.z, zcs, d, dr, dz);
    const double pc = m_.cantilever.potential.slope(d) * (dr * spsi + dz * cpsi);
    m_.substrate.gap(pole ? 0.0 : pt.r, pt.z, 0.0, d, dr, dz);
    const double ps = m_.substrate.potential.slope(d) * (dr * spsi + dz * cpsi);
    pr.s0.push_back(s0);
    pr.r.push_back(pole ? 0.0 : pt.r);
    pr.z.push_back(pt.z);
    pr.tau_s.push_back(m_.law.tension_s(ls, lphi));
    pr.tau_phi.push_back(m_.law.tension_phi(ls, lphi));
    pr.Pi_cantilever.push_back(pc);
    pr.Pi_substrate.push_back(ps);
  }
  return pr;
}

double FemSolver::control_value(path::ControlKind kind, const Eigen::VectorXd& u) const {
  const double zp = coefficient(u, 1, 0), zcs = u(index_zcs());
  switch (kind) {
    case path::ControlKind::CantileverPosition: return zcs;
    case path::ControlKind::PoleHeight: return zp;
    case path::ControlKind::SouthPoleHeight: return coefficient(u, 1, static_cast<int>(map_[1].size()) - 1);
    case path::ControlKind::Arclength: return 0.0; // not a function of u alone
    case path::ControlKind::PoleGap: {
      double d, dr, dz;
      m_.cantilever.gap(0.0, zp, zcs, d, dr, dz);
      return d;
    }
  }
  return 0.0;
}

namespace {
class FemLinearisation final : public path::Linearisation {
 public:
  /// Rows scaled by D as in the Newton solve, so that the pivoting sees equations of one size.
  FemLinearisation(const SpMat& J, Eigen::VectorXd D) : D_(std::move(D)) {
    const SpMat Js = D_.asDiagonal() * J;
    lu_.analyzePattern(Js);
    lu_.factorize(Js);
  }
  bool ok() const { return lu_.info() == Eigen::Success; }
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const override { return lu_.solve(r.cwiseProduct(D_)); }

 private:
  Eigen::VectorXd D_;
  mutable Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu_;
};
} // namespace

std::unique_ptr<path::Linearisation> FemSolver::linearise(const path::Control& c, const Eigen::VectorXd& u) {
  Eigen::VectorXd F;
  SpMat J;
  if (!residual(c, u, F, &J)) return nullptr;
  J.makeCompressed();
  auto lin = std::make_unique<FemLinearisation>(J, row_scales());
  if (!lin->ok()) return nullptr;
  return lin;
}

} // namespace afm::fem
