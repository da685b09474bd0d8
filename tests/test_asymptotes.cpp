// The analytic laws of model/asymptotes (eqns 10, 13-17) against numbers printed in the paper,
// in the teaching cases' headers (worked by hand there), and against the paper's other form of
// each law. The Reissner slope the solver produces is checked against eqn (13a) in
// test_reissner_curve.cpp, the cubic law (16b) against the PLA capsules in test_capsule_curve.cpp
// and (17b) along a curve in test_pressure_curve.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/case_file.hpp"
#include "model/asymptotes.hpp"
#include "model/model.hpp"

namespace as = afm::model::asymptotes;

namespace {

afm::model::Model shipped(const std::string& stem) {
  return afm::model::make_model(afm::io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml"));
}

} // namespace

TEST(Asymptotes, Eqn10RoundTrip) {
  // PAH/PSS of Fig. 4: E = 252 MPa, h = 25 nm, nu = 0.33.
  const double E = 2.52e8, h = 25e-9, nu = 0.33;
  const as::ShellModuli m = as::moduli_from_polymer(E, h, nu);
  EXPECT_DOUBLE_EQ(m.chi, E * h);
  EXPECT_NEAR(m.kb, 2.52e8 * 1.5625e-23 / (12.0 * 0.8911), 1e-15 * m.kb);
  const as::PolymerShell back = as::polymer_from_moduli(m.chi, m.kb, nu);
  EXPECT_NEAR(back.E, E, 1e-14 * E);
  EXPECT_NEAR(back.h, h, 1e-14 * h);
  // dimensionless: the caption of Fig. 4 prints kb^ = 9.4e-7 (R0 = 7.9 um)
  const double kb_hat = as::kb_hat_from_thickness(h / 7.9e-6, nu);
  EXPECT_NEAR(kb_hat, 9.36522e-7, 1e-11);
  EXPECT_NEAR(as::thickness_from_kb_hat(kb_hat, nu), h / 7.9e-6, 1e-15);
  EXPECT_NEAR(kb_hat, m.kb / (m.chi * 7.9e-6 * 7.9e-6), 1e-15 * kb_hat);
}

TEST(Asymptotes, Eqn10OnTheModelGivesTheCaseThickness) {
  const afm::model::Model m = shipped("teaching_pogorelov");
  EXPECT_NEAR(as::thickness(m) * m.scales.length, 20e-9, 1e-22);
}

TEST(Asymptotes, Eqn13BothFormsAndTheTeachingSlope) {
  const double E = 1e9, h = 20e-9, nu = 0.5, R0 = 2e-6; // teaching_reissner.toml
  const as::ShellModuli m = as::moduli_from_polymer(E, h, nu);
  const double kb_hat = m.kb / (m.chi * R0 * R0);
  // (13a): 4 E h^2 / sqrt(3 (1 - nu^2)) Delta / R0 = 8 sqrt(chi kb) Delta / R0
  const double delta = 40e-9;
  const double f_eh = as::reissner_13a_si(E, h, nu, R0, delta);
  EXPECT_NEAR(as::reissner_13a(kb_hat, delta / R0) * m.chi * R0, f_eh, 1e-14 * f_eh);
  EXPECT_NEAR(8.0 * std::sqrt(m.chi * m.kb) * delta / R0, f_eh, 1e-14 * f_eh);
  // (13b) is (13a) with Delta = Delta_C / 2
  EXPECT_DOUBLE_EQ(as::reissner_13b(kb_hat, 2.0 * delta / R0), as::reissner_13a(kb_hat, delta / R0));
  // the case header: F / Delta_C = 4 E h^2 / (sqrt(2.25) D0) = 0.267 N/m (= 4/15 exactly), 21 nN at 80 nm
  const double slope = as::reissner_slope_13b(kb_hat) * m.chi; // force scale chi R0 over length scale R0
  EXPECT_NEAR(slope, 4.0 / 15.0, 1e-14);
  EXPECT_NEAR(as::reissner_13b(kb_hat, 80e-9 / R0) * m.chi * R0, 21.333e-9, 1e-12);
  // a law with small-strain Poisson ratio 0.3 stiffens the point load by sqrt(Y) = sqrt(1.4)
  EXPECT_NEAR(as::reissner_13a(kb_hat, 0.01, 1.4) / as::reissner_13a(kb_hat, 0.01), std::sqrt(1.4), 1e-15);
}

TEST(Asymptotes, Eqn14BothFormsAndTheTeachingForce) {
  EXPECT_NEAR(as::pogorelov_coefficient(), 22.6, 0.05); // the paper: 12 sqrt(3.56) ~ 22.6
  const double E = 1e9, h = 20e-9, nu = 0.5, R0 = 2e-6; // teaching_pogorelov.toml
  const as::ShellModuli m = as::moduli_from_polymer(E, h, nu);
  const double kb_hat = m.kb / (m.chi * R0 * R0);
  const double delta = 5.0 * h; // the curve's end, Delta/h = 5
  const double f = as::pogorelov_14(kb_hat, h / R0, delta / R0) * m.chi * R0;
  EXPECT_NEAR(f, as::pogorelov_14_si(E, h, nu, R0, delta), 1e-14 * f);
  // by hand: sqrt(3.56 x 5) E h^3 / ((1 - nu^2) R0) = 4.21900 x 5.33333e-9 N; the header says "about 22 nN"
  EXPECT_NEAR(f, std::sqrt(17.8) * 1e9 * 8e-24 / (0.75 * 2e-6), 1e-14 * f);
  EXPECT_NEAR(f, 22.5e-9, 0.05e-9);
  EXPECT_EQ(as::pogorelov_14(kb_hat, h / R0, -1e-3), 0.0);
}

TEST(Asymptotes, Eqn15PAHPSS) {
  // section III-A: h = 25 nm, R0 = 7.9 um, "eqn (15) implies that buckling takes place at Delta ~ 63 nm"
  const double R0 = 7.9e-6, h = 25e-9;
  const double delta = 0.5 * as::buckling_delta_c_15(h / R0) * R0;
  EXPECT_NEAR(delta, 62.5e-9, 1e-20);
  EXPECT_EQ(std::round(delta * 1e9), 63.0);
}

TEST(Asymptotes, Eqn16aTendsTo16b) {
  const double d = 0.1;
  // (16a) = 4 pi Delta^3 / (1 + 4 / (3 P0^)): at P0^ = 4/3 half of (16b)
  EXPECT_NEAR(as::cubic_16a(4.0 / 3.0, d), 0.5 * as::cubic_16b(d), 1e-15);
  EXPECT_NEAR(as::cubic_16b(d), 4.0 * M_PI * 1e-3, 1e-16);
  // chi / (R0 P0) << 1: the relative difference is 4 / (3 P0^)
  const double P0 = 1e6;
  EXPECT_NEAR(as::cubic_16a(P0, d) / as::cubic_16b(d), 1.0 / (1.0 + 4.0 / (3.0 * P0)), 1e-14);
  EXPECT_EQ(as::cubic_16a(0.0, d), 0.0);
}

TEST(Asymptotes, Eqn17TeachingCubic) {
  // teaching_cubic.toml: R0 = 3 um, h = 30 nm, E = 1 MPa, nu = 0.5, liquid core.
  const afm::model::Model m = shipped("teaching_cubic");
  const double R0 = 3e-6, chi = 0.03, kb = 1e6 * 2.7e-23 / 9.0;
  EXPECT_NEAR(m.bending.kb, kb / (chi * R0 * R0), 1e-15);
  // header: F ~ 9.5 nN at Delta_C = 1.2 um; by hand 8 sqrt(chi kb) 0.2 + 4 pi chi R0 0.2^3
  const double f = as::reissner_cubic_17b(m.bending.kb, 0.2) * m.scales.force();
  EXPECT_NEAR(f, 8.0 * std::sqrt(chi * kb) * 0.2 + 4.0 * M_PI * chi * R0 * 0.008, 1e-14 * f);
  EXPECT_NEAR(f, 9.5e-9, 0.05e-9);
  // header: the Reissner and cubic terms are equal at Delta_C ~ 0.28 um
  const double x = as::reissner_range_end(m.bending.kb, 1.0);
  EXPECT_NEAR(as::reissner_13a(m.bending.kb, x), as::cubic_16b(x), 1e-15);
  const double x10 = as::reissner_range_end(m.bending.kb, 0.1);
  EXPECT_NEAR(as::cubic_16b(x10), 0.1 * as::reissner_13a(m.bending.kb, x10), 1e-16);
  EXPECT_NEAR(2.0 * x * R0, 0.28e-6, 0.005e-6);
  // the table of the model: a liquid core is the incompressible limit of (16a)
  const as::AsymptoteValues v = as::at(m, 0.4);
  EXPECT_EQ(v.cubic_16a, v.cubic_16b);
  EXPECT_EQ(v.reissner_cubic_17a, v.reissner_cubic_17b);
  EXPECT_NEAR(v.reissner_cubic_17b * m.scales.force(), f, 1e-14 * f);
}

TEST(Asymptotes, ModelTableWithAGas) {
  const afm::model::Model m = shipped("definity_fig7"); // lipid form, gas core
  const auto rows = as::along(m, {0.0, 0.05, 0.1});
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].reissner_cubic_17a, 0.0);
  const as::AsymptoteValues& v = rows[2];
  const double P0 = m.fluid.PA + 2.0 * m.gamma;
  EXPECT_DOUBLE_EQ(v.cubic_16a, as::cubic_16a(P0, 0.05));
  EXPECT_LT(v.cubic_16a, v.cubic_16b);
  EXPECT_DOUBLE_EQ(v.reissner_cubic_17a, v.reissner_13b + v.cubic_16a);
  EXPECT_DOUBLE_EQ(v.reissner_13b, 4.0 * std::sqrt(m.bending.kb) * 0.1);
  EXPECT_DOUBLE_EQ(v.pogorelov_14, as::pogorelov_14(m.bending.kb, as::thickness_from_kb_hat(m.bending.kb, 0.5), 0.05));
}
