#pragma once
// The range rules of the estimators (docs/estimate.md): which points of a curve each law is
// fitted to. x is Delta_C [m] from the contact point (>= 0, rising), y the force [N].
// The rules look at the branch in a bounded number of bins of consecutive points (their means),
// so that they do not depend on how densely the instrument sampled; the laws are then fitted
// to every point of the range chosen.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/estimate_fits.hpp"

namespace afm::analysis::estimate_detail {

/// Least points (bins) a fitted range must hold.
inline constexpr std::size_t min_points = 5;
/// Longer branches are looked at in this many bins of equal point count for the Reissner window ...
inline constexpr std::size_t reissner_bins = 100;
/// ... and in this many for the buckling point.
inline constexpr std::size_t buckling_bins = 400;
/// Reissner window: every bin within this share of the window's force range of the line ...
inline constexpr double reissner_tolerance = 0.01;
/// ... plus this many noise sigmas (of a bin mean).
inline constexpr double reissner_noise_sigmas = 3.0;
/// Buckling: the local slope falls below this share of the largest earlier local slope (the
/// simulator's buckling criterion, sim metadata "buckling_criterion").
inline constexpr double buckling_slope_drop = 0.7;
/// Pogorelov range: from the buckling point to this multiple of its Delta_C.
inline constexpr double pogorelov_range_factor = 2.0;

/// Consecutive points averaged: bin k holds the points [start[k], start[k + 1]).
struct Bins {
  std::vector<double> x, y, sigma; ///< means, and the noise of each mean
  std::vector<std::size_t> start;  ///< one more entry than bins
  std::size_t size() const { return x.size(); }
};

/// The contact branch of a curve: the rows with Delta_C >= 0, in order, and its bins.
struct Branch {
  std::vector<double> x, y;
  std::size_t left_out = 0;  ///< rows before the contact point (Delta_C < 0)
  double sigma = 0;          ///< force noise of one point [N] (given, else noise_from_scatter)
  std::string sigma_source;  ///< "data" (import's baseline rms) or "scatter"
  Bins reissner, buckling;   ///< at most reissner_bins / buckling_bins bins
};

/// Throws std::invalid_argument when Delta_C does not rise along the branch.
Branch contact_branch(std::span<const double> delta_c, std::span<const double> force, std::optional<double> noise);

/// A range of points [from, to) and the line F = F0 + k Delta_C fitted to them.
struct Window {
  std::size_t from = 0, to = 0; ///< points of the branch
  LinearFit fit;                ///< p = (F0, k)
};

/// The Reissner window, the initial linear part, on the Reissner bins: over bins [i, j) the
/// line fitted to the bins stays within reissner_tolerance x (the force range there) +
/// reissner_noise_sigmas x the bin's sigma of every bin. From the first bin i0 from which
/// min_points bins are linear (the contact's foot, where the interaction potential makes the
/// force rise gently, comes before it) the window grows until the first bin that breaks it,
/// [i0, j0); a start in (i0, j0] whose grown window holds more bins replaces it (the foot's
/// tail), the earliest of the longest. Only bins that end at or before point `point_cap` are
/// used. nullopt when no min_points such bins are linear.
std::optional<Window> reissner_window(const Branch& b, std::size_t point_cap);

/// The buckling point, on the buckling bins: local slopes from least-squares lines over
/// `window` consecutive bins (odd, the smallest >= 3 whose slope noise is below 5% of the
/// initial slope, at most a fifth of the bins); the first window centre whose slope falls below
/// buckling_slope_drop x the largest slope of the earlier centres, confirmed by the mean slope
/// of the next half window staying below it too, detects it. It is then placed by the best
/// split of the bins within two windows of that centre into two least-squares lines (each of
/// at least 3 bins): the buckling point is the last bin of the left line.
struct Buckling {
  std::size_t end = 0;    ///< points [0, end) of the branch come before the buckling point
  double delta_c = 0;     ///< [m], the last bin before it
  double force = 0;       ///< [N]
  double slope_peak = 0;  ///< the largest local slope before the drop [N/m]
  double slope_at = 0;    ///< the local slope that fell below the threshold [N/m]
  double resolution = 0;  ///< [m], the bin spacing there (the buckling point is known to it)
  int window = 0;
};
std::optional<Buckling> find_buckling(const Branch& b);

} // namespace afm::analysis::estimate_detail
