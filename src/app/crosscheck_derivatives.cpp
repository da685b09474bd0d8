#include "app/crosscheck_derivatives.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "analysis/curve_compare.hpp"
#include "model/model.hpp"
#include "sim/curve_derivatives.hpp"

namespace afm::app {
namespace {

/// The zero-force point and exact solutions at each grid value: a curve whose points are where
/// the derivatives are compared.
path::ForceCurve exact_points(const DerivativeTrace& t, const std::vector<double>& grid_hat) {
  path::ForceCurve out;
  out.points.push_back(t.curve->points.front());
  for (double d : grid_hat) {
    const analysis::ExactSolve ex = analysis::solve_at_delta_c(*t.solver, *t.curve, d, t.model);
    if (!ex.ok) {
      char buf[80];
      std::snprintf(buf, sizeof buf, "%s: no exact solve at Delta_C^ = %.5g: ", t.name.c_str(), d);
      throw std::runtime_error(buf + ex.how);
    }
    path::CurvePoint p;
    p.obs = ex.obs;
    p.u = ex.u;
    p.delta_c = d;
    p.control = path::ControlKind::CantileverPosition;
    out.points.push_back(std::move(p));
  }
  return out;
}

} // namespace

DerivativeComparison compare_derivatives(const model::Case& c, const std::vector<std::string>& keys,
                                         const DerivativeTrace& a, const DerivativeTrace& b,
                                         const std::vector<double>& grid, double tolerance) {
  const model::Model m = model::make_model(c);
  std::vector<double> grid_hat;
  for (double d : grid) grid_hat.push_back(d / m.scales.length);
  const path::ForceCurve ca = exact_points(a, grid_hat), cb = exact_points(b, grid_hat);
  const sim::CurveDerivatives da = sim::curve_derivatives(c, *a.solver, ca, keys);
  const sim::CurveDerivatives db = sim::curve_derivatives(c, *b.solver, cb, keys);
  DerivativeComparison out;
  out.json = nlohmann::json::object();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    double diff = 0, scale = 0, at = 0;
    for (std::size_t i = 1; i < ca.points.size(); ++i) { // the zero-force point is not on the grid
      scale = std::max(scale, std::abs(da.dforce[k][i]));
      const double d = std::abs(da.dforce[k][i] - db.dforce[k][i]);
      if (d > diff) diff = d, at = grid[i - 1];
    }
    const double rel = scale > 0 ? diff / scale : 0.0;
    const bool ok = rel <= tolerance;
    out.agree = out.agree && ok;
    out.json[keys[k]] = {{"max_abs_difference_N_per_unit", diff}, {"max_abs_N_per_unit", scale},
                         {"relative", rel}, {"at_delta_c_m", at}, {"tolerance", tolerance}, {"agree", ok}};
    char line[200];
    std::snprintf(line, sizeof line, "  dF/d%s: %s vs %s differ by at most %.3g of its largest value %.4g (at %.1f nm)%s\n",
                  keys[k].c_str(), a.name.c_str(), b.name.c_str(), rel, scale, at * 1e9, ok ? "" : "  DISAGREE");
    out.report += line;
  }
  return out;
}

} // namespace afm::app
