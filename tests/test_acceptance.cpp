// path::acceptable (path/acceptance.hpp): the test every state of a curve and every snapshot's
// solve must pass. Each film is checked against its own wall's regularised zone (eqn 3 below
// delta_reg), each at its smallest gap (for the substrate off the south pole too: a dimple);
// a non-finite observable fails.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "path/acceptance.hpp"

using namespace afm;

namespace {

model::Model two_films() {
  model::Model m;
  m.cantilever.potential = {model::PotentialKind::AttractiveRepulsive, 1e-6, 2e-3, 0.0, 1e-3};
  m.substrate.potential = {model::PotentialKind::AttractiveRepulsive, 1e-5, 4e-3, 0.0, 2e-3};
  return m;
}

path::Observables clear_of_both() {
  path::Observables o;
  o.z_cs = 2.0;
  o.pole_gap = o.min_gap = 1.5e-3;  // above the cantilever's delta_reg (1e-3)
  o.south_pole_height = o.substrate_min_gap = 2.5e-3; // above the substrate's (2e-3)
  return o;
}

TEST(Acceptance, EachFilmAgainstItsOwnRegularisedZone) {
  const model::Model m = two_films();
  std::string why;
  EXPECT_TRUE(path::acceptable(clear_of_both(), m, why)) << why;

  path::Observables o = clear_of_both();
  o.min_gap = 0.9e-3;
  EXPECT_FALSE(path::acceptable(o, m, why));
  EXPECT_NE(why.find("cantilever"), std::string::npos) << why;

  // 1.5e-3 is clear of the cantilever's zone but inside the substrate's, here on a ring around
  // a dimple at the substrate (the south pole itself still clear).
  o = clear_of_both();
  o.substrate_min_gap = 1.5e-3;
  o.substrate_min_gap_r = 0.2;
  EXPECT_FALSE(path::acceptable(o, m, why));
  EXPECT_NE(why.find("substrate"), std::string::npos) << why;

  // A wall without a potential has no regularised zone.
  model::Model bare = m;
  bare.substrate.potential.kind = model::PotentialKind::None;
  EXPECT_TRUE(path::acceptable(o, bare, why)) << why;
}

TEST(Acceptance, NonFiniteObservableFails) {
  const model::Model m = two_films();
  std::string why;
  path::Observables o = clear_of_both();
  o.force_equator = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(path::acceptable(o, m, why));
  EXPECT_EQ(why, "non-finite observable");
  o = clear_of_both();
  o.W_gas = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(path::acceptable(o, m, why));
}

} // namespace
