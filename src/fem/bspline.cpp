#include "fem/bspline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/math/quadrature/gauss.hpp>

namespace afm::fem {

CubicBSpline::CubicBSpline(std::vector<double> breaks) : breaks_(std::move(breaks)) {
  if (breaks_.size() < 2 || breaks_.front() != 0.0 || breaks_.back() != 1.0)
    throw std::invalid_argument("B-spline breakpoints must run from 0 to 1");
  for (size_t i = 1; i < breaks_.size(); ++i)
    if (!(breaks_[i] > breaks_[i - 1])) throw std::invalid_argument("B-spline breakpoints must increase");
  knots_.assign(3, 0.0);
  knots_.insert(knots_.end(), breaks_.begin(), breaks_.end());
  knots_.insert(knots_.end(), 3, 1.0);
}

int CubicBSpline::element_of(double xi) const {
  if (xi <= 0.0) return 0;
  if (xi >= 1.0) return elements() - 1;
  const auto it = std::upper_bound(breaks_.begin(), breaks_.end(), xi);
  return std::clamp(static_cast<int>(it - breaks_.begin()) - 1, 0, elements() - 1);
}

void CubicBSpline::eval(int e, double xi, double out[3][4]) const {
  // The NURBS Book, algorithms A2.2 / A2.3 (basis functions and their derivatives), p = 3.
  constexpr int p = 3;
  const int span = e + p; // knots_[span] <= xi < knots_[span + 1]
  const double* U = knots_.data();
  double ndu[p + 1][p + 1], left[p + 1], right[p + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = xi - U[span + 1 - j];
    right[j] = U[span + j] - xi;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j) out[0][j] = ndu[j][p];
  double a[2][p + 1];
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= 2; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      out[k][r] = d;
      std::swap(s1, s2);
    }
  }
  // multiply by p! / (p - k)!
  for (int j = 0; j <= p; ++j) {
    out[1][j] *= 3.0;
    out[2][j] *= 6.0;
  }
}

namespace {
/// The n-point rule of Boost.Math (its non-negative nodes, ascending, mirrored) mapped to [0, 1].
template <unsigned N>
GaussRule boost_rule() {
  using Rule = boost::math::quadrature::gauss<double, N>;
  const auto& x = Rule::abscissa();
  const auto& w = Rule::weights();
  const size_t half = x.size();
  GaussRule g;
  for (size_t k = half; k-- > 0;) {
    if (x[k] == 0.0) continue; // the centre, added once below
    g.x.push_back(0.5 * (1.0 - x[k]));
    g.w.push_back(0.5 * w[k]);
  }
  for (size_t k = 0; k < half; ++k) {
    g.x.push_back(0.5 * (1.0 + x[k]));
    g.w.push_back(0.5 * w[k]);
  }
  return g;
}
} // namespace

GaussRule gauss_legendre(int n) {
  switch (n) {
    case 1: return boost_rule<1>();
    case 2: return boost_rule<2>();
    case 3: return boost_rule<3>();
    case 4: return boost_rule<4>();
    case 5: return boost_rule<5>();
    case 6: return boost_rule<6>();
    default: throw std::invalid_argument("Gauss-Legendre rules with 1..6 points only");
  }
}

std::vector<double> graded_breaks(const GradingRequest& req) {
  const int E = std::max(4, req.elements);
  const double lB = std::pow(std::max(req.kb, 1e-16), 0.25);
  const double half = 0.5 * M_PI;
  const double sc = std::min(0.8 * half, 1.5 * std::sqrt(2.0 * std::max(req.max_pole_deformation, 0.0)) + 4.0 * lB);
  double ratio = req.ratio;
  if (!(ratio > 0)) ratio = req.dA > 0 ? std::clamp(std::sqrt(lB / req.dA), 2.0, 6.0) : 3.0;
  const double blend = 2.0 * lB;
  auto density = [&](double s) {
    const double d = std::min(s, M_PI - s); // distance from the nearer pole
    const double fine = d <= sc ? 1.0 : std::exp(-(d - sc) / blend);
    return 1.0 + (ratio - 1.0) * fine;
  };
  // cumulative density on a fine grid, inverted at equal shares
  const int G = 20000;
  std::vector<double> cum(G + 1, 0.0);
  for (int i = 1; i <= G; ++i) {
    const double a = M_PI * (i - 1) / G, b = M_PI * i / G;
    cum[static_cast<size_t>(i)] = cum[static_cast<size_t>(i - 1)] + 0.5 * (density(a) + density(b)) * (b - a);
  }
  std::vector<double> x{0.0};
  size_t j = 1;
  for (int k = 1; k < E; ++k) {
    const double target = cum.back() * k / E;
    while (cum[j] < target) ++j;
    const double t = (target - cum[j - 1]) / (cum[j] - cum[j - 1]);
    x.push_back((static_cast<double>(j - 1) + t) / G);
  }
  x.push_back(1.0);
  return x;
}

} // namespace afm::fem
