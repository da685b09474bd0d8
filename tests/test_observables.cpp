// The observable layer (src/observe/): observables and profiles from a sampled meridian, on
// records whose answers are known: the undeformed unit sphere between two flat walls (gaps,
// area, pole curvature; the traction force of eqn (6) against the derivative of the interaction
// energy with respect to the wall's position), its mirrored half, a sphere with a dimple at the
// substrate (the smallest substrate gap on a ring, which the acceptance test must see), and the
// two solvers' own records of the free sphere (volume 4/3 pi, pole curvature 1).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "fem/fem_solver.hpp"
#include "observe/observables.hpp"
#include "path/acceptance.hpp"
#include "problems/cases.hpp"
#include "shooting/multiple_shooting.hpp"

using namespace afm;

namespace {

/// The unit sphere's meridian with centre height zc on [0, s_end], n intervals: points and a
/// composite Simpson rule for the integrals; dz(s0) a change of the height (a dimple).
observe::Meridian sphere(const model::Model& m, double zc, double zcs, double s_end, int n,
                         const std::function<double(double)>& dz = [](double) { return 0.0; }) {
  observe::Meridian mr;
  mr.z_cs = zcs;
  mr.overpressure = 2.0 * m.unloaded_tension();
  mr.volume = 4.0 * M_PI / 3.0;
  const double h = s_end / n;
  for (int i = 0; i <= n; ++i) {
    observe::MeridianPoint p;
    p.s0 = i == n ? s_end : i * h;
    p.r = i == 0 || (i == n && s_end == M_PI) ? 0.0 : std::sin(p.s0);
    p.z = zc + std::cos(p.s0) + dz(p.s0);
    p.psi = p.s0;
    p.n_r = std::sin(p.s0);
    p.n_z = std::cos(p.s0);
    p.kappa_s = p.kappa_phi = 1.0;
    p.tau_s = p.tau_phi = m.unloaded_tension();
    mr.points.push_back(p);
    if (i == 0 || (i == n && s_end == M_PI)) continue; // every integrand vanishes at a pole
    observe::Densities d;
    EXPECT_TRUE(observe::densities(m, p, zcs, d));
    mr.add_node((i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * h / 3.0, d);
  }
  return mr;
}

model::Model lipid() { return model::make_model(testcases::soft_shell()); }

TEST(Observables, SphereBetweenWalls) {
  const model::Model m = lipid();
  const double dA = m.cantilever.potential.dA;
  const double gs = 0.9 * dA, gc = 0.6 * dA, zc = 1.0 + gs, zcs = 2.0 + gs + gc;
  const path::Observables o = observe::observables(sphere(m, zc, zcs, M_PI, 4000), m);
  EXPECT_NEAR(o.pole_gap, gc, 1e-14);
  EXPECT_NEAR(o.min_gap, gc, 1e-14);
  EXPECT_EQ(o.min_gap_r, 0.0);
  EXPECT_NEAR(o.substrate_min_gap, gs, 1e-14);
  EXPECT_EQ(o.substrate_min_gap_r, 0.0);
  EXPECT_NEAR(o.south_pole_height, gs, 1e-14);
  EXPECT_DOUBLE_EQ(o.pole_curvature, 1.0);
  EXPECT_NEAR(o.volume, 4.0 * M_PI / 3.0, 1e-14);
  // area 4 pi: the quadrature's sum and its factor 2 pi per radian (W_s = gamma area)
  model::Model wet = m;
  wet.gamma = 0.5;
  EXPECT_NEAR(observe::observables(sphere(wet, zc, zcs, M_PI, 4000), wet).W_surface, 0.5 * 4.0 * M_PI, 1e-9);
  EXPECT_FALSE(o.ring_contact);
  // inside deltaA of both walls: the contact zone is where the sphere is within deltaA
  EXPECT_NEAR(o.contact_radius, std::sqrt(1.0 - std::pow(1.0 - (dA - gc), 2)), 2e-3);

  // eqn (6) against the rigid sphere's interaction energies: the push on the cantilever is
  // -dW_c/dz_cs, the push transmitted to the substrate -dW_s/dz (the sphere moved up).
  const double h = 1e-6 * dA;
  auto W = [&](double zc_, double zcs_, bool cantilever) {
    const observe::Meridian mr = sphere(m, zc_, zcs_, M_PI, 4000);
    double s = 0.0;
    for (size_t k = 0; k < mr.weight.size(); ++k)
      s += mr.weight[k] * mr.density[k][cantilever ? observe::D_INT_C : observe::D_INT_S];
    return 2.0 * M_PI * s;
  };
  const double Fc = -(W(zc, zcs + h, true) - W(zc, zcs - h, true)) / (2 * h);
  const double Fs = -(W(zc + h, zcs, false) - W(zc - h, zcs, false)) / (2 * h);
  ASSERT_GT(std::abs(Fc), 0.0);
  EXPECT_NEAR(o.force, Fc, 1e-6 * std::abs(Fc));
  EXPECT_NEAR(o.force_equator, Fs, 1e-6 * std::abs(Fs));
}

TEST(Observables, MirroredHalfSphere) {
  const model::Model m = lipid();
  const double g = 0.7 * m.cantilever.potential.dA, zcs = 2.0 + 2.0 * g;
  const observe::Meridian full = sphere(m, 1.0 + g, zcs, M_PI, 4000);
  observe::Meridian half = sphere(m, 1.0 + g, zcs, M_PI / 2, 2000);
  half.mirrored = true;
  const path::Observables a = observe::observables(full, m), b = observe::observables(half, m);
  EXPECT_NEAR(b.force, a.force, 1e-9 * std::abs(a.force));
  EXPECT_EQ(b.substrate_min_gap, b.min_gap);
  EXPECT_NEAR(b.substrate_min_gap, g, 1e-14);
  EXPECT_NEAR(b.W_int, a.W_int, 1e-9 * std::abs(a.W_int));
  EXPECT_NEAR(b.south_pole_height, g, 1e-14);
  const path::Profile pr = observe::profile(half, m);
  ASSERT_EQ(pr.s0.size(), 2 * half.points.size() - 1);
  EXPECT_DOUBLE_EQ(pr.s0.back(), M_PI);
  EXPECT_NEAR(pr.z.back(), g, 1e-14);
  // the walls exchanged in the lower half: the substrate's Pi at the south pole is the
  // cantilever's at the north pole
  EXPECT_EQ(pr.Pi_substrate.back(), pr.Pi_cantilever.front());
}

TEST(Observables, DimpleAtTheSubstrateIsSeen) {
  const model::Model m = lipid();
  const double dreg = m.substrate.potential.delta_reg;
  ASSERT_GT(dreg, 0.0);
  // z + a exp(-(pi - s0)^2 / w^2), w^2 = 0.49 a: the south pole lifted by a, the lowest point
  // on a ring at t^2 = w^2 ln(2a / w^2) with gap a (t^2 / 2a + w^2 / 2a) = 0.589 a.
  const double a = 1.5 * dreg, w2 = 0.49 * a, zc = 1.0;
  auto dimple = [&](double s0) { return a * std::exp(-(M_PI - s0) * (M_PI - s0) / w2); };
  const observe::Meridian mr = sphere(m, zc, 3.0, M_PI, 60000, dimple);
  const path::Observables o = observe::observables(mr, m);
  const double t = std::sqrt(w2 * std::log(2.0 * a / w2));
  EXPECT_NEAR(o.south_pole_height, a, 1e-15);
  EXPECT_NEAR(o.substrate_min_gap, 1.0 - std::cos(t) + dimple(M_PI - t), 1e-8);
  EXPECT_NEAR(o.substrate_min_gap_r, std::sin(t), 1e-4);
  EXPECT_LT(o.substrate_min_gap, dreg);
  EXPECT_FALSE(m.substrate.potential.regularised(o.south_pole_height)); // the pole alone passes
  std::string why;
  EXPECT_FALSE(path::acceptable(o, m, why));
  EXPECT_NE(why.find("substrate"), std::string::npos) << why;
}

TEST(Observables, SolversRecordTheFreeSphere) {
  const model::Model m = testcases::without_walls(testcases::soft_shell());
  fem::FemSettings fs;
  fs.elements = 40;
  fem::FemSolver fem(m, fs);
  shooting::ShootingSolver shoot(m, {});
  const double zcs = 2.3; // gaps 0.15 at both poles
  for (path::EquilibriumSolver* s : {static_cast<path::EquilibriumSolver*>(&fem), static_cast<path::EquilibriumSolver*>(&shoot)}) {
    SCOPED_TRACE(s->name());
    const Eigen::VectorXd u = s->sphere_guess(testcases::at(zcs));
    const observe::Meridian mr = s->meridian(u);
    EXPECT_EQ(mr.mirrored, s == &shoot && !shoot.pole_to_pole());
    const path::Observables o = s->observe(u);
    EXPECT_NEAR(o.volume, 4.0 * M_PI / 3.0, 1e-6);
    EXPECT_NEAR(o.pole_curvature, 1.0, 1e-3); // FEM: the least-squares sphere of 40 elements
    EXPECT_NEAR(o.south_pole_curvature, 1.0, 1e-3);
    EXPECT_NEAR(o.pole_gap, 0.15, 1e-7);
    EXPECT_NEAR(o.min_gap, 0.15, 1e-7);
    EXPECT_NEAR(o.substrate_min_gap, 0.15, 1e-7);
    EXPECT_NEAR(o.W_stretch, 0.0, 1e-10);
    // the record's points lie on the sphere
    double worst = 0.0;
    for (const auto& p : mr.points) worst = std::max(worst, std::abs(std::hypot(p.r, p.z - 1.15) - 1.0));
    EXPECT_LT(worst, 1e-6);
  }
}

} // namespace
