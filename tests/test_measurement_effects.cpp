// Measurement effects (model/measurement_effects.hpp, issue 12 step 1): each transform is the
// law docs/effects.md states, exact at its off value, invertible to rounding, and its
// derivatives are those of the law; the effect table names every effect once.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "model/effects.hpp"
#include "model/measurement_effects.hpp"

using namespace afm::model;

namespace {

/// A Reissner-like curve with a cubic upturn, SI: Delta_C up to 200 nm, F up to ~40 nN.
void sample_curve(std::vector<double>& d, std::vector<double>& f) {
  d.clear();
  f.clear();
  for (int i = 0; i <= 40; ++i) {
    const double x = 5e-9 * i;
    d.push_back(x);
    f.push_back(0.15 * x + 2e12 * x * x * x);
  }
}

MeasurementEffects all_on() {
  MeasurementEffects e;
  e.cantilever_stiffness = 0.08;
  e.contact_offset = -12e-9;
  e.force_offset = 0.7e-9;
  e.force_tilt = 2e-3;
  e.sensitivity_scale = 1.13;
  return e;
}

} // namespace

TEST(MeasurementEffects, OffIsTheIdentityExactly) {
  std::vector<double> d, f;
  sample_curve(d, f);
  std::vector<double> d2 = d, f2 = f;
  const MeasurementEffects off;
  EXPECT_FALSE(off.any());
  apply_measurement(off, d2, f2);
  EXPECT_EQ(d2, d);
  EXPECT_EQ(f2, f);
  remove_measurement(off, d2, f2);
  EXPECT_EQ(d2, d);
  EXPECT_EQ(f2, f);
}

TEST(MeasurementEffects, EachTransformIsItsLaw) {
  const double dc = 80e-9, F = 12e-9;
  {
    MeasurementEffects e;
    e.cantilever_stiffness = 0.05;
    EXPECT_TRUE(e.any());
    const MeasuredPoint p = measure(e, dc, F);
    EXPECT_DOUBLE_EQ(p.delta, dc + F / 0.05); // the deflection F / k_c left in the displacement
    EXPECT_EQ(p.force, F);
  }
  {
    MeasurementEffects e;
    e.contact_offset = 7e-9;
    const MeasuredPoint p = measure(e, dc, F);
    EXPECT_DOUBLE_EQ(p.delta, dc + 7e-9);
    EXPECT_EQ(p.force, F);
  }
  {
    MeasurementEffects e;
    e.force_offset = -0.4e-9;
    e.force_tilt = 3e-3;
    const MeasuredPoint p = measure(e, dc, F);
    EXPECT_EQ(p.delta, dc);
    EXPECT_DOUBLE_EQ(p.force, F - 0.4e-9 + 3e-3 * dc);
  }
  {
    MeasurementEffects e;
    e.sensitivity_scale = 0.9;
    const MeasuredPoint p = measure(e, dc, F);
    EXPECT_EQ(p.delta, dc);
    EXPECT_DOUBLE_EQ(p.force, 0.9 * F);
  }
  {
    // the tilt acts on the measured displacement, which carries the compliance and the offset
    const MeasurementEffects e = all_on();
    const MeasuredPoint p = measure(e, dc, F);
    const double dm = dc + F / 0.08 - 12e-9;
    EXPECT_DOUBLE_EQ(p.delta, dm);
    EXPECT_DOUBLE_EQ(p.force, 1.13 * F + 0.7e-9 + 2e-3 * dm);
  }
}

TEST(MeasurementEffects, RemoveIsTheInverseOfApply) {
  std::vector<double> d, f;
  sample_curve(d, f);
  std::vector<double> d2 = d, f2 = f;
  const MeasurementEffects e = all_on();
  apply_measurement(e, d2, f2);
  double moved = 0;
  for (size_t i = 0; i < d.size(); ++i) moved = std::max(moved, std::abs(d2[i] - d[i]));
  EXPECT_GT(moved, 1e-7); // the transform did something
  remove_measurement(e, d2, f2);
  for (size_t i = 0; i < d.size(); ++i) {
    EXPECT_NEAR(d2[i], d[i], 1e-15 * 1e-6) << i;
    EXPECT_NEAR(f2[i], f[i], 1e-15 * 1e-7) << i;
  }
  // and the other way round: measured -> model -> measured
  std::vector<double> dm = d, fm = f;
  remove_measurement(e, dm, fm);
  apply_measurement(e, dm, fm);
  for (size_t i = 0; i < d.size(); ++i) {
    EXPECT_NEAR(dm[i], d[i], 1e-15 * 1e-6) << i;
    EXPECT_NEAR(fm[i], f[i], 1e-15 * 1e-7) << i;
  }
}

TEST(MeasurementEffects, DifferentLengthsAreRejected) {
  std::vector<double> d{1, 2}, f{1};
  EXPECT_THROW(apply_measurement(all_on(), d, f), std::invalid_argument);
  EXPECT_THROW(remove_measurement(all_on(), d, f), std::invalid_argument);
}

TEST(MeasurementEffects, DerivativesAgreeWithCentralDifferences) {
  const MeasurementEffects e = all_on();
  const double dc = 60e-9, F = 9e-9;
  const MeasurementDerivatives D = measure_derivatives(e, dc, F);
  auto check = [&](auto perturb, double h, double dd, double df, const char* what) {
    MeasurementEffects ep = e, em = e;
    double Fp = F, Fm = F;
    perturb(ep, Fp, h);
    perturb(em, Fm, -h);
    const MeasuredPoint a = measure(ep, dc, Fp), b = measure(em, dc, Fm);
    const double fd_d = (a.delta - b.delta) / (2 * h), fd_f = (a.force - b.force) / (2 * h);
    EXPECT_NEAR(dd, fd_d, 1e-6 * (std::abs(fd_d) + 1e-12)) << what;
    EXPECT_NEAR(df, fd_f, 1e-6 * (std::abs(fd_f) + 1e-12)) << what;
  };
  check([](MeasurementEffects&, double& f, double h) { f += h; }, 1e-12, D.ddelta_dF, D.dforce_dF, "F");
  check([](MeasurementEffects& x, double&, double h) { *x.cantilever_stiffness += h; }, 1e-5, D.ddelta_dkc,
        D.dforce_dkc, "k_c");
  check([](MeasurementEffects& x, double&, double h) { x.contact_offset += h; }, 1e-10, D.ddelta_doffset,
        D.dforce_doffset, "contact_offset");
  check([](MeasurementEffects& x, double&, double h) { x.force_offset += h; }, 1e-11, 0.0, D.dforce_da,
        "force_offset");
  check([](MeasurementEffects& x, double&, double h) { x.force_tilt += h; }, 1e-5, 0.0, D.dforce_db, "force_tilt");
  check([](MeasurementEffects& x, double&, double h) { x.sensitivity_scale += h; }, 1e-4, 0.0, D.dforce_ds,
        "sensitivity_scale");
}

TEST(EffectLibrary, NamesAreStableAndUnique) {
  const std::vector<std::string> expected{"plastic_bending", "prestress",        "gas_leakage",
                                          "drainage",        "cantilever_compliance", "contact_offset",
                                          "force_baseline",  "sensitivity_scale"};
  std::set<std::string> names, keys;
  for (const Effect& e : effect_library()) {
    EXPECT_TRUE(names.insert(std::string(e.name)).second) << e.name;
    for (const EffectParameter& p : e.parameters) EXPECT_TRUE(keys.insert(std::string(p.key)).second) << p.key;
  }
  for (const std::string& n : expected) {
    const Effect* e = find_effect(n);
    ASSERT_NE(e, nullptr) << n;
    EXPECT_NE(e->kind, EffectKind::Core) << n;
  }
  EXPECT_EQ(find_effect("friction"), nullptr);
  EXPECT_EQ(find_effect("plastic_bending")->parameters.size(), 2u);
  EXPECT_TRUE(find_effect("plastic_bending")->alternatives);
  EXPECT_EQ(find_effect("force_baseline")->parameters[1].key, "force_tilt");
}

TEST(EffectLibrary, EffectOnFollowsTheCase) {
  Case c;
  for (const Effect& e : effect_library()) EXPECT_FALSE(effect_on(c, e)) << e.name;
  c.effects.measurement.force_tilt = 1e-3;
  c.effects.measurement.cantilever_stiffness = 0.1;
  c.effects.prestretch = 1.01;
  c.fluid.polytropic_exponent = 0.0;
  EXPECT_TRUE(effect_on(c, *find_effect("force_baseline")));
  EXPECT_TRUE(effect_on(c, *find_effect("cantilever_compliance")));
  EXPECT_TRUE(effect_on(c, *find_effect("prestress")));
  EXPECT_TRUE(effect_on(c, *find_effect("gas_leakage")));
  EXPECT_FALSE(effect_on(c, *find_effect("sensitivity_scale")));
  EXPECT_FALSE(effect_on(c, *find_effect("plastic_bending")));
  c.fluid.kind = FluidKind::Liquid;
  EXPECT_FALSE(effect_on(c, *find_effect("gas_leakage")));
}
