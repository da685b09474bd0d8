// The effect library's cases and off values through the case file (issue 12, "what it must show"):
//  - cases/ has one teaching case per effect of the library, cases/teaching_<name>.toml, with
//    that effect on and every other effect of the library off (an isobaric base counts as
//    gas_leakage for effect_on and is allowed);
//  - every key of [effects] written at its off value leaves the model as the case without the
//    section: the switches that select the effects' terms are exactly off, so each term takes
//    its early return (membrane_laws.hpp, fluid.hpp, bending.hpp) and the curve is today's
//    (EffectsCurve.OffValuesGiveTodaysCurve traces that; this test needs no curve).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/case_file.hpp"
#include "model/effects.hpp"
#include "model/model.hpp"

using namespace afm;

namespace {

std::string slurp_case(const std::string& stem) {
  std::ifstream in(std::string(AFM_SOURCE_DIR) + "/cases/" + stem + ".toml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

TEST(EffectTeachingCases, OnePerEffectWithOnlyThatEffectOn) {
  int physical = 0, measurement = 0;
  for (const model::Effect& e : model::effect_library()) {
    if (e.kind == model::EffectKind::Core) continue;
    SCOPED_TRACE(std::string(e.name));
    const std::string path = std::string(AFM_SOURCE_DIR) + "/cases/teaching_" + std::string(e.name) + ".toml";
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const model::Case c = io::read_case(path);
    EXPECT_TRUE(model::effect_on(c, e));
    // an isobaric core (polytropic_exponent = 0, the teaching_pogorelov shell's choice, made to
    // remove the pressure rise) counts as gas_leakage by effect_on: allowed as the base's own
    const bool isobaric_base = c.fluid.kind == model::FluidKind::Gas && c.fluid.polytropic_exponent == 0.0;
    for (const model::Effect& other : model::effect_library())
      if (other.name != e.name && !(other.name == "gas_leakage" && isobaric_base))
        EXPECT_FALSE(model::effect_on(c, other)) << other.name;
    EXPECT_NO_THROW(model::make_model(c));
    (e.kind == model::EffectKind::Physical ? physical : measurement)++;
  }
  EXPECT_EQ(physical, 4);    // plastic_bending, prestress, gas_leakage, drainage
  EXPECT_EQ(measurement, 4); // cantilever_compliance, contact_offset, force_baseline, sensitivity_scale
}

TEST(EffectOffValues, ExplicitOffKeysLeaveTheModelAsWithout) {
  // teaching_cubic: a liquid capsule, so drainage_compliance is a key that applies
  const std::string base_text = slurp_case("teaching_cubic");
  ASSERT_EQ(base_text.find("[effects]"), std::string::npos);
  const std::string off_text = base_text + R"(
[effects]
prestretch = 1
drainage_compliance = "0 m^3/Pa"
contact = "frictionless"
contact_offset = "0 nm"
force_offset = "0 N"
force_tilt = "0 N/m"
sensitivity_scale = 1
)";
  const model::Case base = io::parse_case(base_text, "cases/teaching_cubic.toml");
  const model::Case off = io::parse_case(off_text, "cases/teaching_cubic_off.toml");
  for (const model::Effect& e : model::effect_library()) EXPECT_FALSE(model::effect_on(off, e)) << e.name;
  EXPECT_FALSE(off.effects.measurement.any());
  const model::Model mb = model::make_model(base), mo = model::make_model(off);
  EXPECT_EQ(mo.law.prestretch, 1.0);        // W = W_sf exactly (membrane_laws.hpp)
  EXPECT_EQ(mo.unloaded_tension(), 0.0);
  EXPECT_EQ(mo.fluid.drainage, 0.0);        // eqn (8b) exactly (fluid.hpp)
  EXPECT_FALSE(mo.bending.plastic());       // the elastic bending law (bending.hpp)
  EXPECT_EQ(mo.fluid.P0, mb.fluid.P0);      // no Laplace overpressure added to the gas law
  // the rest of the model is the base's
  EXPECT_EQ(mo.groups.kb_hat, mb.groups.kb_hat);
  EXPECT_EQ(mo.groups.PA_hat, mb.groups.PA_hat);
  EXPECT_EQ(mo.groups.W0_hat, mb.groups.W0_hat);
  EXPECT_EQ(mo.fluid.g, mb.fluid.g);
  EXPECT_EQ(mo.bending.kb, mb.bending.kb);
}
