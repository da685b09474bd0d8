#pragma once
// The response type of one force-deformation curve (the columns `regime`, `exponent_end` and
// `linear_slope_N_per_m` of sweep.csv): the sequence of the paper's regimes, section II-B,
// read from the curve's local log-log slope and the tracer's buckling event.
//
// The points used are those of the contact branch whose Delta_C exceeds every earlier one (past
// a fold in z_cs the branch comes back and then goes on: the envelope is a function of
// Delta_C again), with Delta_C >= 5 % of the branch's end and F > 0 (the first few percent
// are the film's thinning and the adhesion's offset, where d ln F / d ln Delta_C means
// nothing). The local exponent of interval j is
//   n_j = ln(F_{j+1} / F_j) / ln(Delta_{j+1} / Delta_j)
// (1: Reissner's line, eqn 13; 1/2: Pogorelov, eqn 14; 3: the cubic law, eqn 16), and n_end
// that of the secant over the last 10 % of the branch. Then:
//   - buckling found (path/continuation.hpp's event): "reissner>pogorelov", and ">UP" when
//     the last 10 % lie past the buckling point and n_end >= 1 (the dimpled shell stiffens
//     again, Fig. 4(b)'s upturn);
//   - else "cubic" when n_j >= 1.5 on every interval from one starting at or below
//     Delta_C = 0.15 R0 to the end (curved up from the start; section III-C, kb^ ~ 1e-6);
//   - else "reissner>UP" when n_end >= 1.25 (curved up, section III-B);
//   - else "reissner>softening" when n_end < 0.8 (curved down without a buckling event);
//   - else "reissner".
// UP is "pressure" when the fluid carries a share of the force at the end of the branch: eqn
// (16a)'s contact-region term (16b for a liquid; none for an isobaric gas) at least 10 % of F
// there; else "stiffening" (the contact region's stretching, which curves a Reissner branch up
// before buckling even with an isobaric gas).
// Fewer than 3 intervals: no sequence (empty), with a note.
#include <optional>
#include <string>
#include <vector>

#include "model/model.hpp"

namespace afm::sim {

namespace regime_rule {
inline constexpr double kSkipFraction = 0.05;  ///< points below this fraction of the end are skipped
inline constexpr double kEndFraction = 0.10;   ///< n_end: the secant over the last 10 %
inline constexpr double kCurvedUp = 1.25;      ///< n_end at or above: curved up
inline constexpr double kCurvedDown = 0.8;     ///< n_end below: curved down
inline constexpr double kPostBucklingUp = 1.0; ///< n_end at or above after buckling: stiffening again
inline constexpr double kCubic = 1.5;          ///< the exponent of a cubic start...
inline constexpr double kCubicOnset = 0.15;    ///< ...reached by this Delta_C / R0
inline constexpr double kFluidShare = 0.10;    ///< eqn (16a) / F at the end for "pressure"
} // namespace regime_rule

struct Regime {
  std::string sequence;                ///< "reissner>pogorelov", ...; empty: not classified
  std::string note;                    ///< why not classified
  std::optional<double> exponent_end;  ///< n_end
  std::optional<double> fluid_share;   ///< eqn (16a) (16b for a liquid) / F at the end
  /// Least-squares dF/dDelta_C [N/m] over the linear part, every envelope point from
  /// Delta_C = 0 to the buckling point, or else to where the local exponent reaches kCurvedUp
  /// and stays there to the end, or else to the end; at least 3 points.
  std::optional<double> linear_slope;
  std::optional<double> linear_end;    ///< the linear part's last Delta_C [m]
};

/// Classifies the contact branch (Delta_C [m] from the zero-force point, F [N]) of the case
/// whose model is `m`. `post_buckling` false: the curve was ended at its buckling event
/// (SweepSpec::stop_at_buckling), so a buckled branch is "reissner>pogorelov" without the ">UP"
/// test (the few points past the buckling point are not a post-buckling branch), however few
/// intervals it has (the event alone decides).
Regime classify_regime(const std::vector<double>& delta_c_m, const std::vector<double>& force_N,
                       std::optional<double> buckling_delta_c_m, const model::Model& m, bool post_buckling = true);

} // namespace afm::sim
