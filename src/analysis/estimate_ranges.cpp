#include "analysis/estimate_ranges.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace afm::analysis::estimate_detail {
namespace {

const Basis& line_basis() {
  static const Basis b{[](double) { return 1.0; }, [](double x) { return x; }};
  return b;
}

double median_spacing(const std::vector<double>& x, std::size_t from, std::size_t to) {
  std::vector<double> d;
  for (std::size_t i = from + 1; i < to; ++i) d.push_back(x[i] - x[i - 1]);
  if (d.empty()) return 0;
  auto mid = d.begin() + d.size() / 2;
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

Bins make_bins(const Branch& b, std::size_t max) {
  Bins out;
  const std::size_t n = b.x.size(), k = std::min(n, max);
  out.start.assign(1, 0);
  for (std::size_t j = 1; j <= k; ++j) {
    const std::size_t start = out.start.back(), end = j * n / k;
    double sx = 0, sy = 0;
    for (std::size_t i = start; i < end; ++i) sx += b.x[i], sy += b.y[i];
    const double m = static_cast<double>(end - start);
    out.x.push_back(sx / m);
    out.y.push_back(sy / m);
    out.sigma.push_back(b.sigma / std::sqrt(m));
    out.start.push_back(end);
  }
  return out;
}

/// Sums of a straight-line least-squares fit, extendable one point at a time.
struct LineSums {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  void add(double x, double y) { n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y, syy += y * y; }
  /// (F0, k); k = 0 for a degenerate set.
  std::pair<double, double> line() const {
    const double det = n * sxx - sx * sx;
    const double k = det > 0 ? (n * sxy - sx * sy) / det : 0.0;
    return {(sy - k * sx) / n, k};
  }
  double rss() const {
    const auto [k0, k1] = line();
    return std::max(0.0, syy - k0 * sy - k1 * sxy);
  }
};

/// Whether every bin of [i, j) is within the Reissner bound of the line through them.
bool linear(const Bins& b, std::size_t i, std::size_t j) {
  LineSums s;
  double fmin = INFINITY, fmax = -INFINITY;
  for (std::size_t k = i; k < j; ++k) {
    s.add(b.x[k], b.y[k]);
    fmin = std::min(fmin, b.y[k]), fmax = std::max(fmax, b.y[k]);
  }
  const auto [k0, k1] = s.line();
  for (std::size_t k = i; k < j; ++k)
    if (std::abs(b.y[k] - (k0 + k1 * b.x[k])) > reissner_tolerance * (fmax - fmin) + reissner_noise_sigmas * b.sigma[k])
      return false;
  return true;
}

/// The split k of bins [lo, hi) into lines over [lo, k) and [k, hi) with the least total RSS.
std::size_t best_split(const Bins& b, std::size_t lo, std::size_t hi) {
  std::size_t best = lo + 3;
  double best_rss = INFINITY;
  for (std::size_t k = lo + 3; k + 3 <= hi; ++k) {
    LineSums l, r;
    for (std::size_t i = lo; i < k; ++i) l.add(b.x[i], b.y[i]);
    for (std::size_t i = k; i < hi; ++i) r.add(b.x[i], b.y[i]);
    if (const double rss = l.rss() + r.rss(); rss < best_rss) best_rss = rss, best = k;
  }
  return best;
}

} // namespace

Branch contact_branch(std::span<const double> delta_c, std::span<const double> force, std::optional<double> noise) {
  Branch b;
  for (std::size_t i = 0; i < delta_c.size(); ++i) {
    if (delta_c[i] < 0) {
      ++b.left_out;
      continue;
    }
    if (!b.x.empty() && !(delta_c[i] > b.x.back()))
      throw std::invalid_argument("DATA: Delta_C does not rise after the contact point (row " + std::to_string(i + 1) +
                                  ": " + std::to_string(delta_c[i]) + " m after " + std::to_string(b.x.back()) +
                                  " m); allowed: the contact branch in order of rising Delta_C");
    b.x.push_back(delta_c[i]);
    b.y.push_back(force[i]);
  }
  if (noise && *noise > 0) {
    b.sigma = *noise;
    b.sigma_source = "data";
  } else {
    b.sigma = noise_from_scatter(b.x, b.y);
    b.sigma_source = "scatter";
  }
  b.reissner = make_bins(b, reissner_bins);
  b.buckling = make_bins(b, buckling_bins);
  return b;
}

std::optional<Window> reissner_window(const Branch& br, std::size_t point_cap) {
  const Bins& b = br.reissner;
  std::size_t cap = 0;
  while (cap < b.size() && b.start[cap + 1] <= point_cap) ++cap;
  auto grown = [&](std::size_t i) { // end of the linear window from bin i, or i when none
    if (i + min_points > cap || !linear(b, i, i + min_points)) return i;
    std::size_t j = i + min_points;
    while (j < cap && linear(b, i, j + 1)) ++j;
    return j;
  };
  for (std::size_t i0 = 0; i0 + min_points <= cap; ++i0) {
    const std::size_t j0 = grown(i0);
    if (j0 == i0) continue;
    std::size_t i = i0, j = j0;
    for (std::size_t k = i0 + 1; k <= j0; ++k)
      if (const std::size_t jk = grown(k); jk > k && jk - k > j - i) i = k, j = jk;
    Window w{b.start[i], b.start[j], {}};
    w.fit = fit_linear(br.x, br.y, w.from, w.to, line_basis());
    return w;
  }
  return std::nullopt;
}

std::optional<Buckling> find_buckling(const Branch& br) {
  const Bins& b = br.buckling;
  const std::size_t n = b.size();
  if (n < 2 * min_points) return std::nullopt;
  const LinearFit initial = fit_linear(b.x, b.y, 0, std::max(min_points, n / 10), line_basis());
  const double s_ref = std::abs(initial.p(1));
  const double dx = median_spacing(b.x, 0, n);
  if (!(s_ref > 0) || !(dx > 0)) return std::nullopt;
  const double sigma = *std::max_element(b.sigma.begin(), b.sigma.end());
  int w = 3;
  const int w_max = std::max(3, static_cast<int>(n / 5) | 1);
  while (w < w_max && sigma * std::sqrt(12.0 / (w * (double(w) * w - 1))) / dx > 0.05 * s_ref) w += 2;
  const std::size_t half = w / 2;
  std::vector<double> slope(n, 0.0);
  for (std::size_t c = half; c + half < n; ++c)
    slope[c] = fit_linear(b.x, b.y, c - half, c + half + 1, line_basis()).p(1);
  double peak = -INFINITY;
  for (std::size_t c = half; c + half < n; ++c) {
    if (peak > 0 && slope[c] < buckling_slope_drop * peak) {
      double after = 0;
      std::size_t k = 0;
      for (std::size_t j = c + 1; j <= c + half && j + half < n; ++j, ++k) after += slope[j];
      if (k == 0 || after / k < buckling_slope_drop * peak) {
        const std::size_t lo = c >= 2 * std::size_t(w) ? c - 2 * w : 0, hi = std::min(n, c + 2 * w + 1);
        const std::size_t split = hi - lo >= 6 ? best_split(b, lo, hi) : c + 1;
        Buckling r;
        r.end = b.start[split];
        r.delta_c = b.x[split - 1];
        r.force = b.y[split - 1];
        r.slope_peak = peak;
        r.slope_at = slope[c];
        r.resolution = median_spacing(b.x, lo, hi);
        r.window = w;
        return r;
      }
    }
    peak = std::max(peak, slope[c]);
  }
  return std::nullopt;
}

} // namespace afm::analysis::estimate_detail
