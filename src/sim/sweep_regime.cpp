#include "sim/sweep_regime.hpp"

#include <cmath>
#include <cstddef>

#include "model/asymptotes.hpp"

namespace afm::sim {
namespace {

using namespace regime_rule;

double exponent(double d0, double f0, double d1, double f1) { return std::log(f1 / f0) / std::log(d1 / d0); }

/// The first interval from which every interval to the end has n >= level; n.size() when the
/// last one is below.
std::size_t stays_from(const std::vector<double>& n, double level) {
  std::size_t j = n.size();
  while (j > 0 && n[j - 1] >= level) --j;
  return j;
}

} // namespace

Regime classify_regime(const std::vector<double>& dc, const std::vector<double>& f,
                       std::optional<double> buckling, const model::Model& m, bool post_buckling) {
  Regime r;
  std::vector<double> ex, ey; // the envelope: each point beyond every earlier Delta_C
  for (std::size_t i = 0; i < dc.size() && i < f.size(); ++i)
    if (ex.empty() || dc[i] > ex.back()) ex.push_back(dc[i]), ey.push_back(f[i]);
  if (ex.empty()) {
    r.note = "no contact branch";
    return r;
  }
  const double end = ex.back();

  std::vector<double> x, y; // the envelope's usable points
  for (std::size_t i = 0; i < ex.size(); ++i)
    if (ex[i] >= kSkipFraction * end && ex[i] > 0 && ey[i] > 0) x.push_back(ex[i]), y.push_back(ey[i]);
  std::vector<double> n; // n[j]: interval (x[j], x[j+1])
  for (std::size_t j = 0; j + 1 < x.size(); ++j) n.push_back(exponent(x[j], y[j], x[j + 1], y[j + 1]));

  std::size_t a = 0; // n_end's secant: from the last point at or below (1 - kEndFraction) of the end
  if (n.size() >= 3) {
    a = x.size() - 2;
    while (a > 0 && x[a] > (1 - kEndFraction) * x.back()) --a;
    r.exponent_end = exponent(x[a], y[a], x.back(), y.back());
    const bool resists = m.fluid.kind == model::FluidKind::Liquid || m.fluid.g > 0;
    const double f16 = resists ? model::asymptotes::at(m, x.back() / m.scales.length).cubic_16a * m.scales.force() : 0;
    r.fluid_share = f16 / y.back();
  }

  double lin_end = end;
  if (buckling) lin_end = *buckling;
  else if (const std::size_t j = stays_from(n, kCurvedUp); j < n.size()) lin_end = x[j];
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int used = 0;
  for (std::size_t i = 0; i < ex.size() && ex[i] <= lin_end; ++i, ++used)
    sx += ex[i], sy += ey[i], sxx += ex[i] * ex[i], sxy += ex[i] * ey[i];
  if (used >= 3) {
    r.linear_slope = (used * sxy - sx * sy) / (used * sxx - sx * sx);
    r.linear_end = lin_end;
  }

  if (buckling && !post_buckling) { // ended at the event: it alone is the classification
    r.sequence = "reissner>pogorelov";
    return r;
  }
  if (n.size() < 3) {
    r.note = "fewer than 3 intervals with F > 0 beyond 5% of the branch";
    return r;
  }
  const double ne = *r.exponent_end;
  const std::string up = *r.fluid_share >= kFluidShare ? "pressure" : "stiffening";
  if (buckling) {
    r.sequence = "reissner>pogorelov";
    if (post_buckling && x[a] >= *buckling && ne >= kPostBucklingUp) r.sequence += ">" + up;
    return r;
  }
  if (const std::size_t j = stays_from(n, kCubic); j < n.size() && x[j] <= kCubicOnset * m.scales.length) {
    r.sequence = "cubic";
    return r;
  }
  if (ne >= kCurvedUp) r.sequence = "reissner>" + up;
  else if (ne < kCurvedDown) r.sequence = "reissner>softening";
  else r.sequence = "reissner";
  return r;
}

} // namespace afm::sim
