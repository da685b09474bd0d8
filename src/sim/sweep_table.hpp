#pragma once
// The outputs of a sweep built from its point records: DIR/sweep.csv, one row per point in
// grid order, and DIR/sweep.json (the grid, what each group is solved for, the case, timings).
// Numbers are printed with 10 significant digits from the records alone, so the table does not
// depend on the thread count, on the order points finished in, or on resuming.
//
// sweep.csv columns: point; one per axis (its key: SI value, or the group's value); one per
// input a group axis is solved for (its key, SI); model_kb_hat, model_PA_hat, model_W0_hat,
// model_gamma_hat, model_dA_hat (eqn 9 for the point's case); status; reason; points (on the
// contact branch); delta_c_end_m (the largest Delta_C reached); delta_c_monotone_m (where
// Delta_C first turns back at a fold in z_cs: the end of the part F_at reads, empty past it,
// sim::SimulatedCurve::force_at); buckling_delta_c_m; buckling_force_N; regime; exponent_end;
// fluid_share_end; linear_slope_N_per_m; linear_end_m (sim/sweep_regime.hpp); reissner_slope_13b_N_per_m
// (eqn 13b, dF/dDelta_C = 4 sqrt(Y chi kb) / R0 with the law's 2-d Young's modulus Y chi);
// F_at_<d>nm_N for each --at. An empty cell: no value (no buckling, no curve there, ...).
#include <string>
#include <nlohmann/json.hpp>

#include "sim/sweep.hpp"

namespace afm::sim {

/// One row's cells in the column order of sweep_csv's header.
std::vector<std::string> sweep_header(const SweepSpec& s);
std::vector<std::string> sweep_row(const SweepSpec& s, const PointRecord& r);
/// The whole table.
std::string sweep_csv(const SweepSpec& s, const SweepResult& result);

/// sweep.json: identity, case, grid (axes, spacing, values, the inputs each group is solved
/// for), --at, and with a result the counts by status and regime and the timings; without one
/// (a sweep just started) status "running".
nlohmann::json sweep_json(const SweepSpec& s, const SweepResult* result);

/// Writes DIR/sweep.csv and DIR/sweep.json, each atomically.
void write_sweep(const SweepSpec& s, const SweepResult& result);

} // namespace afm::sim
