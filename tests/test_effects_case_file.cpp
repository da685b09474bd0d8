// The [effects] section of a case file (issue 12): every key read in SI, absent = off, every
// bad value rejected naming the key, the value and the rule; the effect keys by name
// (sim::case_keys) read and switched on like every other key.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "io/case_file.hpp"
#include "model/effects.hpp"
#include "sim/case_keys.hpp"

namespace {

using afm::io::parse_case;
using afm::model::Case;

const std::string kPolymer = R"(
[shell]
radius = "2 um"
youngs_modulus = "30 MPa"
thickness = "20 nm"

[cantilever]
w0 = "1e-4 N/m"
delta_a = "50 nm"

[run]
max_deformation = "400 nm"
)";

Case with_effects(const std::string& effects, const std::string& base = kPolymer) {
  return parse_case(base + "\n[effects]\n" + effects, "cases/x.toml");
}

std::string error_of(const std::string& effects, const std::string& base = kPolymer) {
  try {
    with_effects(effects, base);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "parsed without an error: " << effects;
  return "";
}

void expect_error(const std::string& effects, std::initializer_list<std::string> parts,
                  const std::string& base = kPolymer) {
  const std::string what = error_of(effects, base);
  EXPECT_NE(what.find("case file cases/x.toml: [effects]"), std::string::npos) << what;
  for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << what;
}

} // namespace

TEST(EffectsSection, AbsentIsOff) {
  const Case c = parse_case(kPolymer, "cases/x.toml");
  for (const auto& e : afm::model::effect_library()) EXPECT_FALSE(afm::model::effect_on(c, e)) << e.name;
  EXPECT_FALSE(c.effects.measurement.any());
  const Case empty = with_effects("");
  EXPECT_FALSE(empty.effects.measurement.any());
}

TEST(EffectsSection, MeasurementKeysInSI) {
  const Case c = with_effects(R"(
cantilever_stiffness = "0.06 N/m"
contact_offset = "-15 nm"
force_offset = "0.5 nN"
force_tilt = "2 mN/m"
sensitivity_scale = 1.1
contact = "frictionless"
)");
  const auto& m = c.effects.measurement;
  ASSERT_TRUE(m.cantilever_stiffness);
  EXPECT_DOUBLE_EQ(*m.cantilever_stiffness, 0.06);
  EXPECT_DOUBLE_EQ(m.contact_offset, -15e-9);
  EXPECT_DOUBLE_EQ(m.force_offset, 0.5e-9);
  EXPECT_DOUBLE_EQ(m.force_tilt, 2e-3);
  EXPECT_DOUBLE_EQ(m.sensitivity_scale, 1.1);
  EXPECT_TRUE(m.any());
}

TEST(EffectsSection, BadMeasurementValuesNameKeyValueAndRule) {
  expect_error("cantilever_stiffness = \"-1 N/m\"", {"cantilever_stiffness = \"-1 N/m\"", "must be > 0"});
  expect_error("cantilever_stiffness = \"1 nm\"", {"cantilever_stiffness", "a tension"});
  expect_error("sensitivity_scale = 0", {"sensitivity_scale = 0", "must be > 0"});
  expect_error("contact_offset = \"5 um\"", {"contact_offset = \"5 um\"", "diameter"});
  expect_error("force_offset = \"1 m\"", {"force_offset", "a force"});
  expect_error("cantilever_stifness = 1", {"unknown key", "did you mean \"cantilever_stiffness\""});
}

const std::string kLipidLiquid = R"(
[shell]
radius = "2 um"
area_dilatation_modulus = "0.2 N/m"
bending_modulus = "5e-16 N*m"

[fluid]
kind = "liquid"

[cantilever]
w0 = "1e-4 N/m"
delta_a = "50 nm"

[run]
max_deformation = "400 nm"
)";

TEST(EffectsSection, PhysicalKeysInSI) {
  const Case c = with_effects("yield_stress = \"30 MPa\"\nprestretch = 1.02");
  ASSERT_TRUE(c.effects.yield_stress);
  EXPECT_DOUBLE_EQ(*c.effects.yield_stress, 30e6);
  EXPECT_DOUBLE_EQ(c.effects.prestretch, 1.02);
  const Case d = with_effects("yield_moment = \"2 nN\"\ndrainage_compliance = \"0.01 um^3/Pa\"", kLipidLiquid);
  EXPECT_DOUBLE_EQ(*d.effects.yield_moment, 2e-9);
  EXPECT_DOUBLE_EQ(d.effects.drainage_compliance, 1e-20);
  EXPECT_TRUE(afm::model::effect_on(d, *afm::model::find_effect("drainage")));
  EXPECT_TRUE(afm::model::effect_on(d, *afm::model::find_effect("plastic_bending")));
}

TEST(EffectsSection, BadPhysicalValuesNameKeyValueAndRule) {
  expect_error("prestretch = 0.99", {"prestretch = 0.99", "[1, 2]"});
  expect_error("yield_stress = \"-3 MPa\"", {"yield_stress = \"-3 MPa\"", "must be > 0"});
  expect_error("yield_stress = \"3 MPa\"\nyield_moment = \"1 nN\"", {"yield_stress", "yield_moment", "give one"});
  expect_error("yield_stress = \"3 MPa\"", {"yield_stress", "polymer form", "yield_moment"}, kLipidLiquid);
  expect_error("drainage_compliance = \"1 um^3/Pa\"", {"drainage_compliance", "liquid", "polytropic_exponent"});
  expect_error("drainage_compliance = -1e-20", {"drainage_compliance = -1e-20", "must be >= 0"}, kLipidLiquid);
  expect_error("drainage_compliance = \"1 nm\"", {"drainage_compliance", "a volume compliance"}, kLipidLiquid);
}

TEST(EffectsSection, NoSlipContactIsOutsideTheLibrary) {
  expect_error("contact = \"no-slip\"", {"contact = \"no-slip\"", "history", "docs/effects.md"});
  expect_error("contact = \"sticky\"", {"contact = \"sticky\"", "\"frictionless\" or \"no-slip\""});
}

TEST(EffectKeys, ReadAndSwitchedOnByName) {
  Case c = parse_case(kPolymer, "cases/x.toml");
  using afm::sim::get_key;
  using afm::sim::key_applies;
  using afm::sim::set_key;
  EXPECT_EQ(get_key(c, "contact_offset"), 0.0);
  EXPECT_EQ(get_key(c, "effects.sensitivity_scale"), 1.0);
  EXPECT_FALSE(key_applies(c, "cantilever_stiffness"));
  EXPECT_THROW(get_key(c, "cantilever_stiffness"), std::invalid_argument);
  // a bad value leaves the effect off
  EXPECT_THROW(set_key(c, "cantilever_stiffness", -2.0), std::invalid_argument);
  EXPECT_FALSE(c.effects.measurement.cantilever_stiffness);
  set_key(c, "cantilever_stiffness", 0.2);
  EXPECT_TRUE(key_applies(c, "cantilever_stiffness"));
  EXPECT_EQ(get_key(c, "effects.cantilever_stiffness"), 0.2);
  set_key(c, "force_tilt", -3e-3); // either sign
  EXPECT_EQ(c.effects.measurement.force_tilt, -3e-3);
  EXPECT_THROW(set_key(c, "sensitivity_scale", 0.0), std::invalid_argument);
  EXPECT_EQ(afm::sim::find_key("contact_offset").sign, afm::sim::Sign::Any);
  // the two spellings of the plastic moment replace each other
  set_key(c, "yield_moment", 1e-9);
  set_key(c, "yield_stress", 2e7);
  EXPECT_FALSE(c.effects.yield_moment);
  EXPECT_EQ(get_key(c, "yield_stress"), 2e7);
  set_key(c, "yield_moment", 1e-9);
  EXPECT_FALSE(c.effects.yield_stress);
  EXPECT_THROW(set_key(c, "prestretch", 0.9), std::invalid_argument);
  set_key(c, "effects.prestretch", 1.01);
  EXPECT_EQ(c.effects.prestretch, 1.01);
  EXPECT_FALSE(key_applies(c, "drainage_compliance")); // a gas
  // every parameter of the library is a case key
  for (const auto& e : afm::model::effect_library())
    for (const auto& p : e.parameters) EXPECT_NO_THROW(afm::sim::find_key(p.key)) << p.key;
}
