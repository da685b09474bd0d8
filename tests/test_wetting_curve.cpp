// Different wetting on cantilever and substrate (issue 3, item 3): cases/teaching_wetting.toml,
// the shell of teaching_reissner.toml with a substrate film ten times as adhesive and twice as
// wide. The arrangement is solved pole to pole through the wall homotopy. Checked:
//  - the Reissner slope (eqn 13b) is the wetting's no more than the film's share: the slope of
//    F against Delta_C over the linear part equals the symmetric case's within 3 %;
//  - the shell is not symmetric about its equator: at the zero-force point the substrate's
//    film under the south pole is thicker than the cantilever's over the north pole, as the two
//    potentials' ranges (deltaA 20 nm against 10 nm) say it should;
//  - the two force computations (cantilever and substrate tractions, eqn 6) agree, which for
//    a shell not symmetric about its equator is the vertical balance of the whole shell.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/case_file.hpp"
#include "problems/cases.hpp"
#include "problems/run_curve.hpp"

namespace afm {
namespace {

using testcases::repo_case;

/// Least-squares slope dF/dDelta_C over Delta_C in [lo, hi] (dimensionless).
double slope(const path::ForceCurve& c, double lo, double hi) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& p : c.points) {
    if (p.delta_c < lo || p.delta_c > hi) continue;
    n += 1; sx += p.delta_c; sy += p.obs.force; sxx += p.delta_c * p.delta_c; sxy += p.delta_c * p.obs.force;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(WettingCurve, DifferentFilmsKeepTheReissnerSlopeAndBreakTheSymmetry) {
  const model::Case cw = repo_case("teaching_wetting"), cs = repo_case("teaching_reissner");
  const auto w = testcases::trace(cw, 30, 1e-8, 0, "odeint");
  const auto s = testcases::trace(cs, 30, 1e-8, 0, "odeint");
  ASSERT_TRUE(w->curve.complete) << w->curve.reason;
  ASSERT_TRUE(s->curve.complete) << s->curve.reason;
  ASSERT_TRUE(w->solver->pole_to_pole());
  const double R0 = cw.shell.radius;
  const double sw = slope(w->curve, 20e-9 / R0, 80e-9 / R0), ss = slope(s->curve, 20e-9 / R0, 80e-9 / R0);
  std::printf("slope 20-80 nm: different wetting %.5g, same wetting %.5g (ratio %.4f)\n", sw, ss, sw / ss);
  EXPECT_NEAR(sw / ss, 1.0, 0.03);

  const auto& zero = w->curve.points.front().obs;
  const double film_top = zero.pole_gap, film_bottom = zero.south_pole_height;
  std::printf("zero-force films: cantilever %.3f nm, substrate %.3f nm\n", film_top * R0 * 1e9, film_bottom * R0 * 1e9);
  EXPECT_GT(film_bottom / film_top, 1.5);
  EXPECT_LT(film_bottom / film_top, 2.5);

  const double fmax = w->curve.points.back().obs.force;
  for (const auto& p : w->curve.points) EXPECT_NEAR(p.obs.force, p.obs.force_equator, 1e-4 * fmax);
}

} // namespace
} // namespace afm
