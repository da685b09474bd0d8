#include "analysis/contact_point.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace afm::analysis {

namespace {

std::string contact_num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

struct Line {
  double p0 = 0, p1 = 0, rms = 0;
  double at(double u) const { return p0 + p1 * u; }
};

Line fit_line(std::span<const double> u, std::span<const double> f, std::size_t n) {
  double su = 0, sf = 0, suu = 0, suf = 0;
  for (std::size_t i = 0; i < n; ++i) su += u[i], sf += f[i], suu += u[i] * u[i], suf += u[i] * f[i];
  const double den = n * suu - su * su;
  Line l;
  l.p1 = den != 0 ? (n * suf - su * sf) / den : 0.0;
  l.p0 = (sf - l.p1 * su) / n;
  double r2 = 0;
  for (std::size_t i = 0; i < n; ++i) r2 += std::pow(f[i] - l.at(u[i]), 2);
  l.rms = std::sqrt(r2 / std::max<std::size_t>(n - 2, 1));
  return l;
}

/// Least squares of the piecewise model for one u_c over the first n points (scaled data).
struct Piecewise {
  using Vec = Eigen::Matrix<double, 5, 1>;
  using Mat = Eigen::Matrix<double, 5, 5>;
  static constexpr int kParams = 6; ///< a, b, c1, c2, c3 and u_c
  std::span<const double> x, f;
  std::size_t n;
  struct Fit {
    double rss;
    Vec p;
  };
  static Vec row(double x, double xc) {
    const double d = std::max(x - xc, 0.0);
    return Vec(1.0, std::min(x, xc), d, d * d, d * d * d);
  }
  Fit at(double xc) const {
    Mat A = Mat::Zero();
    Vec b = Vec::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec r = row(x[i], xc);
      A.selfadjointView<Eigen::Lower>().rankUpdate(r);
      b += r * f[i];
    }
    Fit r{0, A.selfadjointView<Eigen::Lower>().ldlt().solve(b)};
    for (std::size_t i = 0; i < n; ++i) r.rss += std::pow(f[i] - row(x[i], xc).dot(r.p), 2);
    return r;
  }
};

std::size_t count_above(std::span<const double> x, std::size_t n, double xc) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) k += x[i] > xc;
  return k;
}

} // namespace

ContactResult baseline_and_contact(std::span<const double> height, std::span<const double> force,
                                   double spring_constant, const ContactOptions& o) {
  const std::size_t n = height.size();
  if (n < 10 || force.size() != n)
    throw std::invalid_argument("approach: " + std::to_string(n) + " points; at least 10 needed for baseline and contact point");
  if (!(spring_constant > 0)) throw std::invalid_argument("spring constant must be > 0 for Delta_C = travel - F/k");
  ContactResult r;
  r.travel_sign = height[n - 1] < height[0] ? 1.0 : -1.0;
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = r.travel_sign * (height[0] - height[i]);
  const double U = *std::max_element(u.begin(), u.end());
  if (!(U > 0)) throw std::invalid_argument("approach: the height does not move");
  const double F0 = *std::max_element(force.begin(), force.end()) - *std::min_element(force.begin(), force.end());
  const double Fs = F0 > 0 ? F0 : 1.0;
  std::vector<double> x(n), f(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = u[i] / U, f[i] = force[i] / Fs;

  double uc = 0;
  Line base;
  if (o.contact_height) {
    r.method = "given";
    uc = r.travel_sign * (height[0] - *o.contact_height) / U;
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    if (uc < *lo || uc > *hi)
      throw std::invalid_argument("--contact-point " + contact_num(*o.contact_height) + " m is outside the approach's heights [" +
                                  contact_num(std::min(height[0], height[n - 1])) + ", " + contact_num(std::max(height[0], height[n - 1])) + "] m");
    std::vector<double> xb, fb;
    for (std::size_t i = 0; i < n; ++i)
      if (x[i] < uc) xb.push_back(x[i]), fb.push_back(f[i]);
    if (xb.size() < 3) throw std::invalid_argument("--contact-point leaves fewer than 3 approach points before contact for the baseline");
    base = fit_line(xb, fb, xb.size());
    r.fitted_points = xb.size();
    r.noise = base.rms * Fs;
  } else {
    const std::size_t n0 = std::max<std::size_t>(5, n / 5);
    const Line first = fit_line(x, f, n0);
    std::vector<double> res(n);
    for (std::size_t i = 0; i < n; ++i) res[i] = f[i] - first.at(x[i]);
    const std::size_t imax = static_cast<std::size_t>(std::max_element(res.begin(), res.end()) - res.begin());
    if (res[imax] < 8 * first.rms || imax < n0) {
      const bool falls = *std::min_element(res.begin(), res.end()) < -8 * first.rms;
      throw std::invalid_argument("no contact found in the approach: the force rises " + contact_num(res[imax] * Fs) +
                                  " N above the first fifth's baseline (noise " + contact_num(first.rms * Fs) + " N)" +
                                  (falls ? "; it falls instead, is the deflection's sign flipped?" : "") +
                                  "; give the contact point with --contact-point");
    }
    std::size_t we = imax;
    for (double frac : {o.fit_fraction, 0.6, 1.0}) {
      we = imax;
      while (we > 0 && res[we] > frac * res[imax]) --we;
      std::size_t rising = 0;
      for (std::size_t i = 0; i <= we; ++i) rising += res[i] > 0.05 * res[imax];
      if (rising >= 6) break;
      we = imax;
    }
    const std::size_t nw = we + 1;
    const Piecewise pw{x, f, nw};
    const std::size_t jmin = std::max<std::size_t>(3, nw / 20);
    if (nw < jmin + 6) throw std::invalid_argument("approach: too few points before the force rises to fit a baseline");
    const std::size_t step = std::max<std::size_t>(1, (nw - jmin) / 300);
    double best = INFINITY, xbest = x[jmin];
    std::size_t jbest = jmin;
    for (std::size_t j = jmin; j + 3 < nw; j += step) {
      if (count_above(x, nw, x[j]) < 3) continue;
      const double rss = pw.at(x[j]).rss;
      if (rss < best) best = rss, xbest = x[j], jbest = j;
    }
    const double span = std::abs(x[std::min(jbest + step, nw - 1)] - x[jbest > step ? jbest - step : 0]);
    const double delta = std::max(span, 1e-12) / 40;
    for (int m = -20; m <= 20; ++m) {
      const double xc = xbest + m * delta;
      if (count_above(x, nw, xc) < 3) continue;
      const double rss = pw.at(xc).rss;
      if (rss < best) best = rss, xbest = xc;
    }
    const auto fit = pw.at(xbest);
    const double var = best / static_cast<double>(nw - Piecewise::kParams);
    auto reach = [&](double dir) {
      double d = delta / 4;
      double at = 0;
      for (int m = 0; m < 400; ++m) {
        const double next = at + d;
        const double xc = xbest + dir * next;
        if (xc < x[0] || count_above(x, nw, xc) < 3) return next;
        if (pw.at(xc).rss - best > var) return next;
        at = next;
        if (m % 40 == 39) d *= 2;
      }
      return at;
    };
    uc = xbest;
    base = Line{fit.p[0], fit.p[1], std::sqrt(var)};
    r.method = "piecewise-fit";
    r.fitted_points = nw;
    r.noise = std::sqrt(var) * Fs;
    r.contact_uncertainty = 0.5 * (reach(-1) + reach(1)) * U;
    if (o.method == ContactMethod::ZeroForce) {
      r.method = "zero-force";
      std::size_t j = 0;
      for (int pass = 0; pass < 2; ++pass) {
        j = imax;
        while (j > 0 && f[j] - base.at(x[j]) > 0) --j;
        if (j == 0) throw std::invalid_argument("zero-force contact: the baseline-corrected force never crosses zero before its maximum");
        const double g0 = f[j] - base.at(x[j]), g1 = f[j + 1] - base.at(x[j + 1]);
        uc = x[j] + (x[j + 1] - x[j]) * (-g0) / (g1 - g0);
        if (pass == 1) break;
        // The baseline again, ending before an adhesive dip (deeper than 5 noise): twice the
        // dip's depth-to-crossing distance before its deepest point.
        std::size_t jmin = j;
        for (std::size_t i = 0; i <= j; ++i)
          if (f[i] - base.at(x[i]) < f[jmin] - base.at(x[jmin])) jmin = i;
        if (f[jmin] - base.at(x[jmin]) > -5 * base.rms) break;
        const double cutoff = x[jmin] - 2 * (uc - x[jmin]);
        std::size_t nb = 0;
        while (nb < n && x[nb] < cutoff) ++nb;
        if (nb < 10) break;
        base = fit_line(x, f, nb);
        r.fitted_points = nb;
        r.noise = base.rms * Fs;
      }
      // The zero of a line through the 10 points around the crossing: the last crossing of
      // the noisy data alone comes late; its standard error is that of the line's root.
      r.contact_uncertainty = std::abs(x[j + 1] - x[j]) * U;
      for (int pass = 0; pass < 2; ++pass) {
        std::size_t mid = j;
        while (mid + 1 < n && x[mid + 1] <= uc) ++mid;
        const std::size_t a = mid >= 4 ? mid - 4 : 0, b = std::min(a + 10, n);
        std::vector<double> xs(x.begin() + a, x.begin() + b), gs;
        for (std::size_t i = a; i < b; ++i) gs.push_back(f[i] - base.at(x[i]));
        const Line local = fit_line(xs, gs, xs.size());
        if (!(local.p1 > 0)) break;
        double xm = 0, sxx = 0;
        for (double v : xs) xm += v / xs.size();
        for (double v : xs) sxx += (v - xm) * (v - xm);
        const double lin = -local.p0 / local.p1;
        const double stat = base.rms / local.p1 * std::sqrt(1.0 / xs.size() + (lin - xm) * (lin - xm) / sxx);
        // A parabola through the same points: its root where the curvature matters, and the
        // difference to the line's root as a systematic error.
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < xs.size(); ++i) {
          const double d = xs[i] - xm;
          const Eigen::Vector3d row(1.0, d, d * d);
          A += row * row.transpose();
          rhs += row * gs[i];
        }
        const Eigen::Vector3d q = A.ldlt().solve(rhs);
        double quad = lin;
        const double disc = q[1] * q[1] - 4 * q[2] * q[0];
        if (std::abs(q[2]) > 0 && disc >= 0) {
          const double r1 = xm + (-q[1] + std::sqrt(disc)) / (2 * q[2]), r2 = xm + (-q[1] - std::sqrt(disc)) / (2 * q[2]);
          quad = std::abs(r1 - lin) < std::abs(r2 - lin) ? r1 : r2;
          if (std::abs(quad - lin) > 2 * (xs.back() - xs.front())) quad = lin;
        }
        uc = quad;
        r.contact_uncertainty = std::hypot(stat, quad - lin) * U;
        j = mid;
      }
    }
  }
  r.contact_height = height[0] - r.travel_sign * uc * U;
  r.baseline_slope = -r.travel_sign * base.p1 * Fs / U;
  r.baseline_offset = base.p0 * Fs - r.baseline_slope * height[0];
  r.contact_row = n;
  for (std::size_t i = 0; i < n; ++i) {
    const double fc = (f[i] - base.at(std::min(x[i], uc))) * Fs;
    r.rows.push_back(i);
    r.force.push_back(fc);
    r.delta_c.push_back((x[i] - uc) * U - fc / spring_constant);
    if (r.contact_row == n && x[i] >= uc) r.contact_row = i;
  }
  return r;
}

ContactResult baseline_and_contact(const io::ForceCurve& c, const ContactOptions& o) {
  if (!c.spring_constant)
    throw std::invalid_argument(c.source + ": Delta_C needs the spring constant; give it with --spring-constant N/m");
  const auto& h = c.travel_height();
  if (h.empty()) throw std::invalid_argument(c.source + ": Delta_C needs a height (piezo or measured) column");
  std::vector<double> ha, fa;
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < c.points(); ++i)
    if (c.segment[i] == 0) ha.push_back(h[i]), fa.push_back(c.force[i]), rows.push_back(i);
  try {
    ContactResult r = baseline_and_contact(ha, fa, *c.spring_constant, o);
    r.rows = rows;
    return r;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(c.source + ": " + e.what());
  }
}

} // namespace afm::analysis
