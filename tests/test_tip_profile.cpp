// General tip profiles (Appendix A, A-3 to A-9): the Newton minimum-distance gap against the
// sphere's closed form (A-5, A-6) and a brute-force minimum, its implicit derivatives against
// (A-9) and finite differences, failures that are values, the solvers' Jacobians with a tip,
// a paraboloid of large Rc against the sphere, and the case-file errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fem/fem_solver.hpp"
#include "fem/hyper_dual.hpp"
#include "io/case_file.hpp"
#include "model/dual.hpp"
#include "model/model.hpp"
#include "model/walls.hpp"
#include "problems/cases.hpp"
#include "problems/fem_jacobian.hpp"
#include "shooting/multiple_shooting.hpp"
#include "shooting/shell_equations.hpp"
#include "shooting/shell_system.hpp"

using namespace afm;
using model::TipProfile;
using model::Wall;
using model::WallShape;

namespace {

Wall upper(WallShape shape) {
  Wall w;
  w.side = model::WallSide::Upper;
  w.shape = shape;
  return w;
}
Wall paraboloid(double Rc) {
  Wall w = upper(WallShape::Paraboloid);
  w.tip.kind = TipProfile::Kind::Paraboloid;
  w.tip.Rc = Rc;
  return w;
}
Wall ellipsoid(double a, double c) {
  Wall w = upper(WallShape::Ellipsoid);
  w.tip.kind = TipProfile::Kind::Ellipsoid;
  w.tip.a = a;
  w.tip.c = c;
  return w;
}
Wall sphere(double Rc) {
  Wall w = upper(WallShape::Sphere);
  w.Rc = Rc;
  return w;
}

struct Gap { double delta, d_r, d_z; bool ok; };
Gap gap(const Wall& w, double r, double z, double zw) {
  Gap g{};
  g.ok = w.gap(r, z, zw, g.delta, g.d_r, g.d_z);
  return g;
}

/// Shell points around a tip with its apex at zw: on the axis, beside it, below it, and a
/// little inside it (a penetrated film), all below the apex's centre of curvature.
std::vector<std::pair<double, double>> points_near(double zw, double depth) {
  std::vector<std::pair<double, double>> p;
  for (double r : {0.0, 1e-3, 0.05, 0.2, 0.45, 0.8, 1.3, 2.0})
    for (double dz : {-1.5, -0.4, -0.05, -1e-3, 0.0, 1e-3, 0.3 * depth})
      p.emplace_back(r, zw + dz);
  return p;
}

} // namespace

TEST(TipProfile, EllipsoidWithEqualAxesIsTheSphere) {
  // Apex at zw for the ellipsoid, centre at zw + Rc for the sphere (Wall::apex_offset).
  const double Rc = 0.8, zw = 2.1;
  const Wall e = ellipsoid(Rc, Rc), s = sphere(Rc);
  EXPECT_EQ(e.apex_offset(), 0.0);
  EXPECT_EQ(s.apex_offset(), Rc);
  double worst = 0.0;
  int n = 0;
  for (auto [r, z] : points_near(zw, Rc)) {
    const Gap ge = gap(e, r, z, zw), gs = gap(s, r, z, zw + Rc);
    ASSERT_TRUE(ge.ok) << r << " " << z;
    worst = std::max({worst, std::abs(ge.delta - gs.delta), std::abs(ge.d_r - gs.d_r), std::abs(ge.d_z - gs.d_z)});
    ++n;
  }
  std::printf("ellipsoid a = c = Rc vs sphere (A-5, A-6), %d points: max difference %.2e\n", n, worst);
  EXPECT_LT(worst, 1e-12);
}

namespace {
/// Brute-force distance from (r, z) to the curve sigma -> (sigma, zw + f(sigma)): a dense scan,
/// then golden-section refinement of the best bracket.
template <class F>
double brute_distance(double r, double z, double zw, F f, double lo, double hi) {
  auto d2 = [&](double s) { const double dz = zw + f(s) - z; return (s - r) * (s - r) + dz * dz; };
  const int n = 20000;
  int best = 0;
  for (int i = 1; i <= n; ++i)
    if (d2(lo + (hi - lo) * i / n) < d2(lo + (hi - lo) * best / n)) best = i;
  double a = lo + (hi - lo) * std::max(0, best - 1) / n, b = lo + (hi - lo) * std::min(n, best + 1) / n;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < 200; ++k) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    (d2(x1) < d2(x2) ? b : a) = d2(x1) < d2(x2) ? x2 : x1;
  }
  return std::sqrt(d2(0.5 * (a + b)));
}
} // namespace

TEST(TipProfile, ParaboloidGapIsTheBruteForceMinimumDistance) {
  const double Rc = 1.7, zw = 2.05;
  const Wall w = paraboloid(Rc);
  auto f = [&](double s) { return s * s / (2.0 * Rc); };
  double worst = 0.0, worst_normal = 0.0;
  for (auto [r, z] : points_near(zw, Rc)) {
    const Gap g = gap(w, r, z, zw);
    ASSERT_TRUE(g.ok);
    const double d = brute_distance(r, z, zw, f, -4.0, 4.0);
    const double sign = z < zw + f(r) ? 1.0 : -1.0; // positive outside (below) the tip
    worst = std::max(worst, std::abs(g.delta - sign * d));
    worst_normal = std::max(worst_normal, std::abs(std::hypot(g.d_r, g.d_z) - 1.0));
  }
  std::printf("paraboloid gap vs brute-force minimum distance: max difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(worst_normal, 1e-14);
}

TEST(TipProfile, ElongatedEllipsoidGapIsTheBruteForceMinimumDistance) {
  const double a = 0.6, c = 1.4, zw = 2.0;
  const Wall w = ellipsoid(a, c);
  auto f = [&](double s) { return c * (1.0 - std::sqrt(std::max(0.0, 1.0 - s * s / (a * a)))); };
  double worst = 0.0;
  for (auto [r, z] : points_near(zw, a * a / c)) {
    if (r > a) continue; // the brute-force curve z = f(sigma) ends at sigma = a
    const Gap g = gap(w, r, z, zw);
    ASSERT_TRUE(g.ok);
    const double d = brute_distance(r, z, zw, f, -a, a);
    const double sign = z < zw + f(r) ? 1.0 : -1.0;
    worst = std::max(worst, std::abs(g.delta - sign * d));
  }
  std::printf("ellipsoid (a = 0.6, c = 1.4) gap vs brute-force minimum distance: max difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-9); // the brute-force curve's square root near sigma = a limits it
}

TEST(TipProfile, ClosestPointDerivativesAreThoseOfA9) {
  // sigma_c = r - delta d_r (the foot of the normal); its Dual derivatives against (A-9a, b):
  // d sigma_c/d sigma = 1 / (1 + f'^2 - (z - z_c) f''), d sigma_c/dz = f' / (same).
  using D = Dual<2>;
  const double Rc = 1.3, zw = 2.0;
  const Wall w = paraboloid(Rc);
  double worst = 0.0;
  for (auto [r, z] : points_near(zw, Rc)) {
    D delta, dr, dz;
    ASSERT_TRUE(w.gap(D::variable(r, 0), D::variable(z, 1), D(zw), delta, dr, dz));
    const D sc = D::variable(r, 0) - delta * dr;
    const double f1 = sc.v / Rc, f2 = 1.0 / Rc, zc = zw + sc.v * sc.v / (2.0 * Rc);
    const double den = 1.0 + f1 * f1 - (z - zc) * f2;
    worst = std::max({worst, std::abs(sc.d[0] - 1.0 / den), std::abs(sc.d[1] - f1 / den)});
  }
  std::printf("closest-point derivatives vs (A-9a, b): max difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-12);
}

namespace {
/// Worst difference between Dual derivatives of (delta, d_r, d_z) or (w, w_r, w_z) in
/// (r, z, zw) and central differences, and between the gap's Dual gradient and (d_r, d_z).
struct DerivativeCheck { double fd = 0.0, envelope = 0.0; };
DerivativeCheck check_derivatives(const Wall& w, double zw, bool interaction) {
  using D = Dual<3>;
  DerivativeCheck out;
  auto eval = [&](double r, double z, double zwv, double* v) {
    if (interaction) w.interaction(r, z, zwv, v[0], v[1], v[2]);
    else w.gap(r, z, zwv, v[0], v[1], v[2]);
  };
  for (auto [r, z] : points_near(zw, 0.3)) {
    D x[3] = {D::variable(r, 0), D::variable(z, 1), D::variable(zw, 2)}, v[3];
    if (interaction) w.interaction(x[0], x[1], x[2], v[0], v[1], v[2]);
    else w.gap(x[0], x[1], x[2], v[0], v[1], v[2]);
    if (!interaction)
      out.envelope = std::max({out.envelope, std::abs(v[0].d[0] - v[1].v), std::abs(v[0].d[1] - v[2].v),
                               std::abs(v[0].d[2] + v[2].v)});
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      double p[3] = {r, z, zw}, m[3] = {r, z, zw}, vp[3], vm[3];
      p[k] += h;
      m[k] -= h;
      eval(p[0], p[1], p[2], vp);
      eval(m[0], m[1], m[2], vm);
      for (int i = 0; i < 3; ++i) {
        const double fd = (vp[i] - vm[i]) / (2.0 * h);
        out.fd = std::max(out.fd, std::abs(v[i].d[k] - fd) / std::max(1.0, std::abs(fd)));
      }
    }
  }
  return out;
}
Wall with_potential(Wall w) {
  w.potential.kind = model::PotentialKind::AttractiveRepulsive;
  w.potential.W0 = 1e-3;
  w.potential.dA = 0.05;
  w.potential.delta_reg = 0.15 * w.potential.dA;
  return w;
}
} // namespace

TEST(TipProfile, DualDerivativesMatchFiniteDifferences) {
  const double zw = 2.0;
  for (const Wall& w : {paraboloid(1.3), ellipsoid(0.6, 1.4), ellipsoid(1.5, 0.5)}) {
    const DerivativeCheck g = check_derivatives(w, zw, false);
    const DerivativeCheck i = check_derivatives(with_potential(w), zw, true);
    std::printf("shape %d: gap vs FD %.2e, gradient vs normal %.2e, interaction vs FD %.2e\n",
                static_cast<int>(w.shape), g.fd, g.envelope, i.fd);
    EXPECT_LT(g.fd, 1e-7);
    EXPECT_LT(g.envelope, 1e-12); // (A-8): the gradient of the distance is the unit normal
    EXPECT_LT(i.fd, 1e-6);
  }
}

TEST(TipProfile, HyperDualHessianMatchesDualDifferences) {
  // Second derivatives of delta (the FEM Hessian) against central differences of the
  // Dual gradient: two Newton steps in T carry the implicit function to second order.
  using H = fem::HyperDual<3>;
  using D = Dual<3>;
  const double zw = 2.0, h = 1e-6;
  for (const Wall& w : {paraboloid(1.3), ellipsoid(0.6, 1.4)}) {
    double worst = 0.0;
    for (auto [r, z] : points_near(zw, 0.3)) {
      H x[3] = {H::variable(r, 0), H::variable(z, 1), H::variable(zw, 2)}, delta, dr, dz;
      ASSERT_TRUE(w.gap(x[0], x[1], x[2], delta, dr, dz));
      for (int k = 0; k < 3; ++k) {
        double p[3] = {r, z, zw}, m[3] = {r, z, zw};
        p[k] += h;
        m[k] -= h;
        D dp, dm, a, b;
        w.gap(D::variable(p[0], 0), D::variable(p[1], 1), D::variable(p[2], 2), dp, a, b);
        w.gap(D::variable(m[0], 0), D::variable(m[1], 1), D::variable(m[2], 2), dm, a, b);
        for (int j = 0; j < 3; ++j)
          worst = std::max(worst, std::abs(delta.hess(k, j) - (dp.d[j] - dm.d[j]) / (2.0 * h)));
      }
    }
    std::printf("shape %d: HyperDual Hessian vs FD of Dual gradient %.2e\n", static_cast<int>(w.shape), worst);
    EXPECT_LT(worst, 1e-6);
  }
}

TEST(TipProfile, FailedProjectionIsAValueNotAHangOrNaN) {
  const Wall w = paraboloid(1.0);
  const double zw = 2.0;
  // on the axis, above the apex's centre of curvature (z - zw > Rc): no unique closest point
  const model::TipProjection deep = w.tip.project(0.0, 1.5);
  EXPECT_FALSE(deep.ok);
  EXPECT_NE(deep.why.find("not unique"), std::string::npos) << deep.why;
  const Gap g = gap(w, 0.0, zw + 1.5, zw);
  EXPECT_FALSE(g.ok);
  EXPECT_TRUE(std::isfinite(g.delta) && std::isfinite(g.d_r) && std::isfinite(g.d_z));
  // a non-finite shell point
  const Gap n = gap(w, std::nan(""), 1.0, zw);
  EXPECT_FALSE(n.ok);
  EXPECT_TRUE(std::isfinite(n.delta) && std::isfinite(n.d_r) && std::isfinite(n.d_z));
  // an iteration budget too small to converge
  Wall tight = ellipsoid(0.3, 2.0);
  tight.tip.max_iterations = 1;
  const model::TipProjection p = tight.tip.project(1.0, -0.7);
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.why.find("no convergence"), std::string::npos) << p.why;
  EXPECT_FALSE(gap(tight, 1.0, 1.3, 2.0).ok);
}

namespace {
model::Case tipped(model::Case c, WallShape shape, double size_m) {
  c.cantilever.shape = shape;
  c.cantilever.tip_radius = shape == WallShape::Ellipsoid ? 0.0 : size_m;
  c.cantilever.tip_semi_axis_radial = shape == WallShape::Ellipsoid ? size_m : 0.0;
  c.cantilever.tip_semi_axis_vertical = shape == WallShape::Ellipsoid ? 0.5 * size_m : 0.0;
  return c;
}
} // namespace

TEST(TipProfile, ShootingRightHandSideRefusesAPointWithoutProjection) {
  model::Model m = model::make_model(tipped(testcases::soft_shell(), WallShape::Paraboloid, 4e-6));
  m.cantilever.tip.max_iterations = 1;
  const double zcs = 2.1;
  double y[shooting::N_STATES] = {0.3, zcs - 0.05, 0.3, 0.1, -0.05, 1e-4, 0.0};
  shooting::Closure<double> c;
  EXPECT_EQ(shooting::close_state<double>(m, 0.3, y, zcs, c), 1); // recoverable: the integrator cuts the step
}

TEST(TipProfile, ShootingRightHandSideJacobianMatchesFiniteDifferences) {
  // The Dual Jacobian of the shell equations (what CVODES and the sensitivities use) at
  // states in the film under each tip, against central differences of the right-hand side.
  for (WallShape shape : {WallShape::Paraboloid, WallShape::Ellipsoid}) {
    const model::Model m = model::make_model(tipped(testcases::soft_shell(), shape, 4e-6));
    shooting::ShellSystem sys(m);
    const double p = 0.02, zcs = 2.1;
    sys.set_parameters(p, zcs);
    constexpr int n = shooting::N_STATES, np = shooting::N_PARAMS;
    double worst = 0.0;
    for (double r : {0.05, 0.2, 0.4}) {
      const double s0 = r;
      double y[n] = {r, zcs - 0.03, 0.9 * r, 0.1, -0.05, 1e-4, 0.01};
      double f[n], J[n * n], Jp[n * np];
      ASSERT_EQ(sys.rhs_jacobian(s0, y, f, J, Jp), 0);
      for (int k = 0; k < n + np; ++k) {
        const double h = 1e-7;
        double yp[n], ym[n], fp[n], fm[n];
        std::copy(y, y + n, yp);
        std::copy(y, y + n, ym);
        double pp = p, pm = p, zp = zcs, zm = zcs;
        if (k < n) yp[k] += h, ym[k] -= h;
        else if (k == n + shooting::P_OVER) pp += h, pm -= h;
        else zp += h, zm -= h;
        sys.set_parameters(pp, zp);
        ASSERT_EQ(sys.rhs(s0, yp, fp), 0);
        sys.set_parameters(pm, zm);
        ASSERT_EQ(sys.rhs(s0, ym, fm), 0);
        sys.set_parameters(p, zcs);
        for (int i = 0; i < n; ++i) {
          const double fd = (fp[i] - fm[i]) / (2.0 * h);
          const double an = k < n ? J[i + n * k] : Jp[i + n * (k - n)];
          worst = std::max(worst, std::abs(an - fd) / std::max(1.0, std::abs(fd)));
        }
      }
    }
    std::printf("shape %d: shell right-hand-side Jacobian vs FD %.2e\n", static_cast<int>(shape), worst);
    EXPECT_LT(worst, 1e-6);
  }
}

TEST(TipProfile, FemJacobianWithATipMatchesFiniteDifferences) {
  // The FEM's exact Jacobian (HyperDual through the tip's implicit projection) in contact,
  // as FemJacobian.MatchesFiniteDifferencesInContact does for flat walls.
  model::Case base = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  for (WallShape shape : {WallShape::Paraboloid, WallShape::Ellipsoid}) {
    const model::Model m = model::make_model(tipped(base, shape, 2.0 * base.shell.radius));
    fem::FemSettings fs;
    fs.elements = 40;
    fem::FemSolver solver(m, fs);
    const double dA = m.cantilever.potential.dA;
    Eigen::VectorXd u = solver.sphere_guess({path::ControlKind::PoleGap, 1.2 * dA});
    ASSERT_TRUE(solver.solve({path::ControlKind::PoleGap, 1.2 * dA}, u).ok);
    testcases::perturb_fem_state(solver, u);
    const auto chk = testcases::fem_jacobian_vs_fd(solver, {path::ControlKind::CantileverPosition, 2.1}, u);
    ASSERT_TRUE(chk.evaluated);
    std::printf("shape %d: FEM Jacobian vs FD %.2e (max |J| = %.2e)\n", static_cast<int>(shape), chk.worst, chk.scale);
    EXPECT_LT(chk.worst, 1e-6 * chk.scale); // as the flat-wall FEM test
  }
}

namespace {
/// Shooting approach of the Definity shell to the tip under pole-gap control, down to 0.9 dA
/// (the film's force maximum is near dA).
path::Observables approach(WallShape shape, double Rc_hat) {
  model::Case c = io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  c = tipped(c, shape, Rc_hat * c.shell.radius);
  const model::Model m = model::make_model(c);
  shooting::ShootingSettings set;
  set.integrator = "odeint";
  shooting::ShootingSolver solver(m, set);
  const double dA = m.cantilever.potential.dA;
  Eigen::VectorXd u = solver.sphere_guess({path::ControlKind::PoleGap, 3.0 * dA});
  for (double g : {3.0, 2.0, 1.5, 1.2, 1.0, 0.9}) {
    const auto s = solver.solve({path::ControlKind::PoleGap, g * dA}, u);
    EXPECT_TRUE(s.ok) << s.message;
  }
  path::Observables o = solver.observe(u);
  o.z_cs -= m.cantilever.apex_offset(); // compare apex heights
  return o;
}
} // namespace

TEST(TipProfile, ParaboloidOfLargeRadiusIsTheSphere) {
  // Apex-aligned, the paraboloid lies below the sphere of the same apex radius by
  // sigma^4 / (8 Rc^3) + O(sigma^6 / Rc^5). A potential with slope s(delta) ~ delta^-3..-5 over
  // films delta ~ sigma^2 / 2 changes by at most 5 sigma^2 / (4 Rc^3) in relative terms, so
  // with sigma <= R0 the force differs by less than 1.25 / Rc^3 and falls as Rc^-3.
  double previous = 0.0;
  for (double Rc : {10.0, 20.0}) {
    const path::Observables s = approach(WallShape::Sphere, Rc), p = approach(WallShape::Paraboloid, Rc);
    const double dF = std::abs(p.force / s.force - 1.0);
    std::printf("Rc = %g R0: |F_paraboloid / F_sphere - 1| = %.3e (bound 1.25/Rc^3 = %.2e), "
                "apex height difference %.2e, pole curvature difference %.2e\n",
                Rc, dF, 1.25 / (Rc * Rc * Rc), std::abs(p.z_cs - s.z_cs), std::abs(p.pole_curvature - s.pole_curvature));
    EXPECT_LT(dF, 1.25 / (Rc * Rc * Rc));
    EXPECT_LT(std::abs(p.z_cs - s.z_cs), 1.0 / (Rc * Rc * Rc));
    if (previous > 0.0) {
      EXPECT_GT(previous / dF, 5.0);  // O(Rc^-3): 8 in the limit
      EXPECT_LT(previous / dF, 11.0);
    }
    previous = dF;
  }
}

namespace {
int run_afmshell(const std::string& case_text, std::string& out) {
  const auto dir = std::filesystem::temp_directory_path() / ("afm_tip_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "tip.toml").string(), log = (dir / "log.txt").string();
  std::ofstream(path) << case_text;
  const int rc = std::system((std::string(AFM_BINARY) + " curve " + path + " --out " + (dir / "out").string() +
                              " --no-plot > " + log + " 2>&1").c_str());
  std::stringstream s;
  s << std::ifstream(log).rdbuf();
  out = s.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
const std::string kTipCase = R"([shell]
radius = "2.1 um"
area_dilatation_modulus = "0.19 N/m"
bending_modulus = "5.8e-16 N*m"
[cantilever]
w0 = "1e-4 N/m"
delta_a = "50 nm"
)";
std::string with_tip(const std::string& lines) {
  std::string t = kTipCase;
  return t.replace(t.find("[cantilever]\n"), 13, "[cantilever]\n" + lines) + "[run]\nmax_deformation = \"20 nm\"\n";
}
} // namespace

TEST(TipProfile, BadTipGeometryIsAClearError) {
  struct Bad { std::string lines, expect; };
  const Bad bads[] = {
      {"shape = \"paraboloid\"\ntip_radius = \"-20 um\"\n",
       "[cantilever] tip_radius = \"-20 um\": must be > 0 (the apex radius of curvature Rc of the paraboloid)"},
      {"shape = \"paraboloid\"\n", "[cantilever] tip_radius is missing"},
      {"shape = \"ellipsoid\"\ntip_semi_axis_radial = \"0 um\"\ntip_semi_axis_vertical = \"5 um\"\n",
       "[cantilever] tip_semi_axis_radial = \"0 um\": must be > 0"},
      {"shape = \"ellipsoid\"\ntip_semi_axis_radial = \"5 um\"\ntip_semi_axis_vertical = \"-1 um\"\n",
       "[cantilever] tip_semi_axis_vertical = \"-1 um\": must be > 0"},
      {"shape = \"ellipsoid\"\ntip_radius = \"5 um\"\n", "tip_radius = \"5 um\": does not apply"},
      {"shape = \"paraboloid\"\ntip_radius = \"5 um\"\ntip_semi_axis_radial = \"5 um\"\n",
       "tip_semi_axis_radial = \"5 um\": does not apply"},
      {"shape = \"paraboliod\"\n", "did you mean \"paraboloid\"?"},
  };
  for (const Bad& b : bads) {
    std::string out;
    EXPECT_EQ(run_afmshell(with_tip(b.lines), out), 2) << out;
    EXPECT_NE(out.find(b.expect), std::string::npos) << out;
  }
}

TEST(TipProfile, CaseFileReadsTheTips) {
  const model::Case p = io::parse_case(with_tip("shape = \"paraboloid\"\ntip_radius = \"20 um\"\n"), "p.toml");
  EXPECT_EQ(p.cantilever.shape, WallShape::Paraboloid);
  EXPECT_DOUBLE_EQ(p.cantilever.tip_radius, 20e-6);
  EXPECT_EQ(p.substrate.shape, WallShape::Flat);
  const model::Model mp = model::make_model(p);
  EXPECT_DOUBLE_EQ(mp.cantilever.tip.Rc, 20e-6 / 2.1e-6);
  EXPECT_EQ(mp.cantilever.apex_offset(), 0.0);
  EXPECT_FALSE(mp.symmetric());
  const model::Case e = io::parse_case(
      with_tip("shape = \"ellipsoid\"\ntip_semi_axis_radial = \"3 um\"\ntip_semi_axis_vertical = \"6 um\"\n"), "e.toml");
  EXPECT_EQ(e.cantilever.shape, WallShape::Ellipsoid);
  const model::Model me = model::make_model(e);
  EXPECT_DOUBLE_EQ(me.cantilever.tip.a, 3e-6 / 2.1e-6);
  EXPECT_DOUBLE_EQ(me.cantilever.tip.c, 6e-6 / 2.1e-6);
  EXPECT_EQ(me.cantilever.tip.kind, TipProfile::Kind::Ellipsoid);
}
