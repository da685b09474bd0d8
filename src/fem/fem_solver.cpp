#include "fem/fem_solver.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <cstdio>

#include "fem/hyper_dual.hpp"
#include "observe/observables.hpp"
#include "model/dual.hpp"

namespace afm::fem {
// Inside the solver's members observe() hides the namespace observe: ::afm::observe there.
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

observe::MeridianPoint FemSolver::sample(const Point& pt) const {
  // docs/formulation.md s. 2: lambda_s = |x'|, lambda_phi = r / sin s0,
  // (cos psi, -sin psi) = x' / lambda_s, psi' = (z' r'' - r' z'') / lambda_s^2,
  // K_s = psi' - 1, K_phi = sin psi / sin s0 - 1.
  const double sn = std::sin(pt.s0);
  const double l2 = pt.r1 * pt.r1 + pt.z1 * pt.z1;
  if (!(l2 > 0.0) || !(pt.r > 0.0) || !(sn > 0.0)) throw std::runtime_error("fem: the shape leaves the physical domain");
  ::afm::observe::MeridianPoint p;
  p.s0 = pt.s0;
  p.r = pt.r;
  p.z = pt.z;
  p.lam_s = std::sqrt(l2);
  p.lam_phi = pt.r / sn;
  p.n_r = -pt.z1 / p.lam_s;
  p.n_z = pt.r1 / p.lam_s;
  p.psi = std::atan2(p.n_r, p.n_z);
  const double dpsi = (pt.z1 * pt.r2 - pt.r1 * pt.z2) / l2;
  p.K_s = dpsi - 1.0;
  p.K_phi = p.n_r / sn - 1.0;
  p.kappa_s = dpsi / p.lam_s;
  p.kappa_phi = p.n_r / pt.r;
  p.tau_s = m_.law.tension_s(p.lam_s, p.lam_phi);
  p.tau_phi = m_.law.tension_phi(p.lam_s, p.lam_phi);
  p.m_s = m_.bending.moment_s(p.K_s, p.K_phi);
  p.m_phi = m_.bending.moment_phi(p.K_s, p.K_phi);
  return p;
}

observe::MeridianPoint FemSolver::pole_sample(bool north, const Eigen::VectorXd& u) const {
  // At a pole r = 0 and r' = +-lambda_s: psi' = -z''/r' there, kappa_s = psi' / lambda_s.
  const Point pt = point(u, north ? 0.0 : kPi);
  ::afm::observe::MeridianPoint p;
  p.s0 = pt.s0;
  p.z = pt.z;
  p.psi = north ? 0.0 : kPi;
  p.n_z = north ? 1.0 : -1.0;
  p.lam_s = p.lam_phi = std::hypot(pt.r1, pt.z1);
  p.kappa_s = p.kappa_phi = (north ? -pt.z2 : pt.z2) / (pt.r1 * pt.r1);
  p.K_s = p.K_phi = p.lam_s * p.kappa_s - 1.0;
  p.tau_s = m_.law.tension_s(p.lam_s, p.lam_phi);
  p.tau_phi = m_.law.tension_phi(p.lam_s, p.lam_phi);
  p.m_s = m_.bending.moment_s(p.K_s, p.K_phi);
  p.m_phi = m_.bending.moment_phi(p.K_s, p.K_phi);
  return p;
}

// The FEM solution is sampled from its spline: the integrals with the Gauss rule the energy is
// stationary under (the same points and weights as lagrangian(), so that the force identities
// hold to solver tolerance), the points at samples_per_element even steps of each element.
observe::Meridian FemSolver::meridian(const Eigen::VectorXd& u) {
  ::afm::observe::Meridian mr;
  mr.z_cs = u(index_zcs());
  mr.overpressure = u(index_p());
  const auto& x = basis_.breaks();
  double V = 0;
  for (int e = 0; e < basis_.elements(); ++e) {
    const double xa = x[static_cast<size_t>(e)], hx = x[static_cast<size_t>(e) + 1] - xa;
    for (size_t g = 0; g < gauss_.x.size(); ++g) {
      const double s0 = kPi * (xa + hx * gauss_.x[g]), w = gauss_.w[g] * hx * kPi;
      const Point pt = point(u, s0);
      ::afm::observe::Densities d;
      if (!observe::densities(m_, sample(pt), mr.z_cs, d)) throw std::runtime_error("fem: a wall's gap is undefined on the shape");
      mr.add_node(w, d);
      V += w * (-kPi * pt.r * pt.r * pt.z1); // V = -pi int r^2 z' ds0
    }
  }
  mr.volume = V;
  mr.points.push_back(pole_sample(true, u));
  const int ns = std::max(2, set_.samples_per_element);
  for (int e = 0; e < basis_.elements(); ++e)
    for (int j = 1; j <= ns; ++j) {
      if (e + 1 == basis_.elements() && j == ns) break; // the south pole
      const double s0 = kPi * (x[static_cast<size_t>(e)] + (x[static_cast<size_t>(e) + 1] - x[static_cast<size_t>(e)]) * j / ns);
      mr.points.push_back(sample(point(u, s0)));
    }
  mr.points.push_back(pole_sample(false, u));
  return mr;
}

path::Observables FemSolver::observe(const Eigen::VectorXd& u) {
  return ::afm::observe::observables(meridian(u), m_);
}

path::Profile FemSolver::profile(const Eigen::VectorXd& u) {
  return ::afm::observe::profile(meridian(u), m_);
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
