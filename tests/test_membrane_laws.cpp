// The membrane laws (model/membrane_laws.hpp): the written-out dW/dlambda against its derivation
// from the energy W by dual numbers (nested on Dual<1>, composed from W's second derivatives on
// Dual<N>, both compared) over a grid of stretches, for every law, values and derivatives; against
// finite differences of W; their small-strain moduli (area modulus 1,
// the 2-d Poisson ratio and Young's modulus Reissner's eqn 13 uses); their derivatives on Dual<N>
// against finite differences; and the stretch for a given tension (the shooting closure) as the
// inverse of tension_s.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/dual.hpp"
#include "model/membrane_laws.hpp"

using afm::Dual;
using afm::model::LawKind;
using afm::model::MembraneLaw;

namespace {

std::vector<MembraneLaw> every_law() {
  std::vector<MembraneLaw> laws;
  MembraneLaw nh;
  laws.push_back(nh);
  for (double b : {0.5, 2.0}) {
    MembraneLaw mr;
    mr.kind = LawKind::MooneyRivlin;
    mr.b = b;
    laws.push_back(mr);
  }
  for (double C : {1.0, 10.0}) {
    MembraneLaw sk;
    sk.kind = LawKind::Skalak;
    sk.C = C;
    laws.push_back(sk);
  }
  for (double nu : {0.3, 0.5}) {
    MembraneLaw hk;
    hk.kind = LawKind::Hookean;
    hk.nu = nu;
    laws.push_back(hk);
  }
  return laws;
}

std::vector<double> stretches() {
  std::vector<double> g;
  for (int i = 0; i <= 24; ++i) g.push_back(0.5 + 0.0625 * i); // 0.5 .. 2.0
  return g;
}

} // namespace

TEST(MembraneLaws, WrittenOutTensionsAreTheEnergysDerivativesOnAGrid) {
  // values on double, and values with both derivatives on Dual<3> (the composed path)
  for (const MembraneLaw& law : every_law()) {
    double worst = 0, worst_d = 0;
    for (double l1 : stretches())
      for (double l2 : stretches()) {
        const double ts = law.tension_s_from_energy(l1, l2), tp = law.tension_phi_from_energy(l1, l2);
        const double scale = 1.0 + std::abs(ts) + std::abs(tp);
        worst = std::max(worst, std::abs(law.tension_s(l1, l2) - ts) / scale);
        worst = std::max(worst, std::abs(law.tension_phi(l1, l2) - tp) / scale);
        const Dual<3> a = Dual<3>::variable(l1, 0), b = Dual<3>::variable(l2, 1);
        const auto s3 = law.tension_s(a, b), se = law.tension_s_from_energy(a, b);
        const auto p3 = law.tension_phi(a, b), pe = law.tension_phi_from_energy(a, b);
        for (int k = 0; k < 2; ++k) {
          const double dscale = 1.0 + std::abs(se.d[k]) + std::abs(pe.d[k]);
          worst_d = std::max(worst_d, std::abs(s3.d[k] - se.d[k]) / dscale);
          worst_d = std::max(worst_d, std::abs(p3.d[k] - pe.d[k]) / dscale);
        }
      }
    EXPECT_LT(worst, 1e-14) << "law " << static_cast<int>(law.kind);
    EXPECT_LT(worst_d, 1e-13) << "law " << static_cast<int>(law.kind);
  }
}

TEST(MembraneLaws, TensionsAreTheEnergysDerivativeByFiniteDifferences) {
  // dW/dl by central differences of energy(): an oracle independent of the dual numbers.
  const double h = 1e-5;
  for (const MembraneLaw& law : every_law())
    for (double l1 : {0.7, 1.0, 1.3})
      for (double l2 : {0.8, 1.1, 1.6}) {
        const double d1 = (law.energy(l1 + h, l2) - law.energy(l1 - h, l2)) / (2 * h);
        const double d2 = (law.energy(l1, l2 + h) - law.energy(l1, l2 - h)) / (2 * h);
        EXPECT_NEAR(law.dW_dl1(l1, l2), d1, 1e-8 * (1 + std::abs(d1)));
        EXPECT_NEAR(law.dW_dl2(l1, l2), d2, 1e-8 * (1 + std::abs(d2)));
      }
}

TEST(MembraneLaws, SmallStrainModuli) {
  // tau_s = Y / (1 - nu_s^2) (e1 + nu_s e2) to first order; area modulus Y / (2 (1 - nu_s)) = 1
  for (const MembraneLaw& law : every_law()) {
    const auto ts1 = law.tension_s(Dual<1>::variable(1.0, 0), Dual<1>(1.0));
    const auto ts2 = law.tension_s(Dual<1>(1.0), Dual<1>::variable(1.0, 0));
    EXPECT_NEAR(ts1.v, 0.0, 1e-15);
    const double nu_s = ts2.d[0] / ts1.d[0];
    const double Y = ts1.d[0] * (1.0 - nu_s * nu_s);
    EXPECT_NEAR(nu_s, law.small_strain_poisson(), 1e-14) << static_cast<int>(law.kind);
    EXPECT_NEAR(Y, law.small_strain_youngs(), 1e-14) << static_cast<int>(law.kind);
    EXPECT_NEAR(Y / (2.0 * (1.0 - nu_s)), 1.0, 1e-14) << static_cast<int>(law.kind);
  }
}

TEST(MembraneLaws, DualDerivativesOfTheTensionsMatchFiniteDifferences) {
  // the nested dual part: tension_s on Dual<2> carries d tau / d(l1, l2), i.e. second derivatives of W
  const double h = 1e-6;
  for (const MembraneLaw& law : every_law())
    for (double l1 : {0.75, 1.2})
      for (double l2 : {0.9, 1.4}) {
        const auto ts = law.tension_s(Dual<2>::variable(l1, 0), Dual<2>::variable(l2, 1));
        const auto tp = law.tension_phi(Dual<2>::variable(l1, 0), Dual<2>::variable(l2, 1));
        EXPECT_DOUBLE_EQ(ts.v, law.tension_s(l1, l2));
        EXPECT_NEAR(ts.d[0], (law.tension_s(l1 + h, l2) - law.tension_s(l1 - h, l2)) / (2 * h), 1e-7);
        EXPECT_NEAR(ts.d[1], (law.tension_s(l1, l2 + h) - law.tension_s(l1, l2 - h)) / (2 * h), 1e-7);
        EXPECT_NEAR(tp.d[0], (law.tension_phi(l1 + h, l2) - law.tension_phi(l1 - h, l2)) / (2 * h), 1e-7);
        EXPECT_NEAR(tp.d[1], (law.tension_phi(l1, l2 + h) - law.tension_phi(l1, l2 - h)) / (2 * h), 1e-7);
      }
}

TEST(MembraneLaws, NestedAndComposedDualsAgree) {
  // dW_dl_from_energy nests one dual part on Dual<1> and composes W's second derivatives on
  // Dual<N > 1>: the same numbers
  for (const MembraneLaw& law : every_law())
    for (double l1 : stretches())
      for (double l2 : {0.6, 1.0, 1.5}) {
        const auto t3 = law.tension_s_from_energy(Dual<3>::variable(l1, 0), Dual<3>::variable(l2, 1));
        const auto p3 = law.tension_phi_from_energy(Dual<3>::variable(l1, 0), Dual<3>::variable(l2, 1));
        const auto t1 = law.tension_s_from_energy(Dual<1>::variable(l1, 0), Dual<1>(l2));
        const auto t2 = law.tension_s_from_energy(Dual<1>(l1), Dual<1>::variable(l2, 0));
        const auto p1 = law.tension_phi_from_energy(Dual<1>::variable(l1, 0), Dual<1>(l2));
        const auto p2 = law.tension_phi_from_energy(Dual<1>(l1), Dual<1>::variable(l2, 0));
        const double scale = 1.0 + std::abs(t1.d[0]) + std::abs(t2.d[0]) + std::abs(p1.d[0]) + std::abs(p2.d[0]);
        EXPECT_NEAR(t3.v, t1.v, 1e-14 * scale);
        EXPECT_NEAR(t3.d[0], t1.d[0], 1e-14 * scale);
        EXPECT_NEAR(t3.d[1], t2.d[0], 1e-14 * scale);
        EXPECT_EQ(t3.d[2], 0.0);
        EXPECT_NEAR(p3.d[0], p1.d[0], 1e-14 * scale);
        EXPECT_NEAR(p3.d[1], p2.d[0], 1e-14 * scale);
      }
}

TEST(MembraneLaws, StretchForATensionInvertsTensionS) {
  // Where l1 is the only stretch with that tension (the Skalak law's tension has a minimum
  // below l1 = 1 under azimuthal compression, so a compressive tension can have two roots).
  auto only_root = [](const MembraneLaw& law, double l1, double l2) {
    const double tau = law.tension_s(l1, l2);
    for (int k = 0; k < 400; ++k)
      if (law.tension_s(1e-3 + (l1 - 1e-3) * k / 400.0, l2) >= tau) return false;
    return true;
  };
  int tested = 0;
  for (const MembraneLaw& law : every_law())
    for (double l1 : stretches())
      for (double l2 : {0.6, 1.0, 1.5}) {
        if (!only_root(law, l1, l2)) continue;
        ++tested;
        const double tau = law.tension_s(l1, l2);
        double x = 0;
        ASSERT_TRUE(law.stretch_s_for_tension(tau, l2, l2, x)) << l1 << " " << l2;
        EXPECT_NEAR(x, l1, 1e-13 * l1) << static_cast<int>(law.kind) << " " << l1 << " " << l2;
      }
  EXPECT_GT(tested, 525 / 2); // of 7 laws x 25 x 3 stretches
  // a tension beyond every stretch in [1e-3, 1e3] has no root: a value, not an exception
  MembraneLaw law;
  double x = 0;
  EXPECT_FALSE(law.stretch_s_for_tension(1e12, 1.0, 1.0, x));
  EXPECT_FALSE(law.stretch_s_for_tension(-1e12, 1.0, 1.0, x));
}
