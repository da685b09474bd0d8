// Reproducibility (issue 15): the same case run twice gives byte-identical curve.csv and
// asymptotes.csv, with either integrator; the two integrators' files differ (so the comparison
// can fail).
#include <gtest/gtest.h>
#include <string>
#include "problems/cli.hpp"

using namespace afm;

namespace {
std::string run(const std::string& dir, const std::string& integrator, int k) {
  const std::string out = dir + "/" + integrator + std::to_string(k);
  std::string log;
  const int rc = testcases::run_afmshell(std::string("curve ") + AFM_SOURCE_DIR +
                                             "/cases/teaching_reissner.toml --no-plot -q --points 20 --integrator " +
                                             integrator + " --out " + out,
                                         dir, log);
  EXPECT_EQ(rc, 0) << log;
  return out;
}
} // namespace

TEST(ReproducibleOutput, SameCaseGivesByteIdenticalFiles) {
  const std::string dir = testcases::scratch_dir("repro");
  std::string first_curve[2];
  int i = 0;
  for (const char* integ : {"cvodes", "odeint"}) {
    const std::string a = run(dir, integ, 1), b = run(dir, integ, 2);
    const std::string ca = testcases::slurp(a + "/curve.csv"), cb = testcases::slurp(b + "/curve.csv");
    ASSERT_GT(ca.size(), 100u);
    EXPECT_EQ(ca, cb) << integ;
    EXPECT_EQ(testcases::slurp(a + "/asymptotes.csv"), testcases::slurp(b + "/asymptotes.csv")) << integ;
    first_curve[i++] = ca;
  }
  EXPECT_NE(first_curve[0], first_curve[1]);
}
