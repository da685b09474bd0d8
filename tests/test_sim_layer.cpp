// The shared layer under fit, estimate, sweep and diagnose: case keys by name, the DATA reader
// and sim::simulate's SI curve and its interpolation.
#include <gtest/gtest.h>

#include <fstream>

#include "analysis/deformation_data.hpp"
#include "problems/cases.hpp"
#include "problems/cli.hpp"
#include "sim/case_keys.hpp"
#include "sim/simulate.hpp"

namespace afm {
namespace {

TEST(CaseKeys, ReadAndWriteEveryFormOfName) {
  model::Case c = testcases::soft_shell();
  EXPECT_DOUBLE_EQ(sim::get_key(c, "area_dilatation_modulus"), 0.2);
  EXPECT_DOUBLE_EQ(sim::get_key(c, "shell.radius"), 2e-6);
  sim::set_key(c, "w0", 3e-4);
  EXPECT_DOUBLE_EQ(c.cantilever.w0, 3e-4);
  EXPECT_DOUBLE_EQ(c.substrate.w0, 3e-4);
  sim::set_key(c, "substrate.delta_a", 7e-8);
  EXPECT_DOUBLE_EQ(c.substrate.delta_a, 7e-8);
  EXPECT_DOUBLE_EQ(c.cantilever.delta_a, 50e-9);
  sim::set_key(c, "fluid.ambient_pressure", 2e5);
  EXPECT_DOUBLE_EQ(c.fluid.ambient_pressure, 2e5);
}

TEST(CaseKeys, KeysThatDoNotApplyOrBreakTheirRuleAreErrors) {
  model::Case c = testcases::soft_shell();
  EXPECT_FALSE(sim::key_applies(c, "youngs_modulus"));
  EXPECT_TRUE(sim::key_applies(c, "bending_modulus"));
  EXPECT_FALSE(sim::key_applies(c, "tip_radius")); // flat cantilever
  try {
    sim::get_key(c, "youngs_modulus");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lipid"), std::string::npos) << e.what();
  }
  try {
    sim::find_key("young");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("allowed: radius, youngs_modulus"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sim::set_key(c, "bending_modulus", -1), std::invalid_argument);
  EXPECT_THROW(sim::set_key(c, "poisson_ratio", 0.6), std::invalid_argument);
  EXPECT_THROW(sim::set_key(c, "radius", std::nan("")), std::invalid_argument);
  EXPECT_THROW(sim::set_key(c, "cantilever.radius", 1e-6), std::invalid_argument);
  EXPECT_DOUBLE_EQ(c.shell.poisson_ratio, 0.5); // a refused value changes nothing
}

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string p = dir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

TEST(DeformationData, TwoColumnsWithUnitsOrSi) {
  const std::string dir = testcases::scratch_dir("deformation_data");
  const model::Case c = testcases::soft_shell();
  const auto d = analysis::read_deformation_data(
      write(dir, "a.csv", "# from elsewhere\nDelta (nm),F (nN)\n-5,0.01\n0,0\n10,1.5\n20,3\n30,4.5\n"), c);
  ASSERT_EQ(d.delta_c.size(), 5u);
  EXPECT_DOUBLE_EQ(d.delta_c[2], 10e-9);
  EXPECT_DOUBLE_EQ(d.force[4], 4.5e-9);
  EXPECT_TRUE(d.notes.empty());
  const auto s = analysis::read_deformation_data(write(dir, "b.tsv", "x\ty\n0\t0\n1e-8\t1e-9\n2e-8\t2e-9\n3e-8\t3e-9\n4e-8\t4e-9\n"), c);
  EXPECT_EQ(s.notes.size(), 2u); // both columns read as SI, and said so
  EXPECT_DOUBLE_EQ(s.force[3], 3e-9);
}

TEST(DeformationData, BadFilesNameWhatIsWrong) {
  const std::string dir = testcases::scratch_dir("deformation_data_bad");
  const model::Case c = testcases::soft_shell();
  auto message = [&](const std::string& text) {
    try {
      analysis::read_deformation_data(write(dir, "bad.csv", text), c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("d_nm,F_nN\n0,0\n1,x\n").find("line 3, column 2"), std::string::npos);
  EXPECT_NE(message("d_nN,F_nN\n0,0\n1,1\n2,2\n3,3\n4,4\n").find("not a length"), std::string::npos);
  EXPECT_NE(message("d_nm,F_nm\n0,0\n1,1\n2,2\n3,3\n4,4\n").find("not a force"), std::string::npos);
  EXPECT_NE(message("d_nm,F_nN\n0,0\n1,1\n").find("at least 5"), std::string::npos);
  EXPECT_NE(message("d_nm,F_nN\n-4,0\n-3,1\n-2,2\n-1,3\n0,4\n1,4\n").find("Delta_C > 0"), std::string::npos);
  EXPECT_NE(message("d_nm,F_nN\n0,0\n1,nan\n2,2\n3,3\n4,4\n").find("line 3"), std::string::npos);
}

TEST(Simulate, SiCurveAndItsInterpolationAgreeWithTheTracedPoints) {
  model::Case c = testcases::soft_shell();
  c.run.points = 30;
  c.run.max_deformation = 100e-9;
  const sim::SimulatedCurve s = sim::simulate(c);
  ASSERT_TRUE(s.complete) << s.reason;
  ASSERT_GE(s.delta_c_m.size(), 20u);
  EXPECT_NEAR(s.delta_c_m.back(), 100e-9, 1e-12);
  EXPECT_NEAR(s.monotone_end_m(), 100e-9, 1e-12);
  const double fmax = s.force_N.back();
  for (std::size_t i = 0; i < s.delta_c_m.size(); ++i)
    EXPECT_NEAR(*s.force_at(s.delta_c_m[i]), s.force_N[i], 1e-12 * fmax);
  // Between points the monotone cubic stays between its neighbours.
  for (std::size_t i = 1; i < s.delta_c_m.size(); ++i) {
    const double f = *s.force_at(0.5 * (s.delta_c_m[i - 1] + s.delta_c_m[i]));
    EXPECT_GE(f, std::min(s.force_N[i - 1], s.force_N[i]) - 1e-15);
    EXPECT_LE(f, std::max(s.force_N[i - 1], s.force_N[i]) + 1e-15);
  }
  EXPECT_FALSE(s.force_at(101e-9).has_value());
  EXPECT_THROW(s.forces_at({50e-9, 150e-9}), std::runtime_error);
}

} // namespace
} // namespace afm
