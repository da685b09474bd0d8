#pragma once
// Writing one point's folder of a sweep (sim/sweep.hpp), for the sweep's workers.
#include <cstddef>
#include <nlohmann/json.hpp>

#include "sim/simulate.hpp"
#include "sim/sweep.hpp"

namespace afm::sim {

/// Creates DIR/points/NNNN and removes its metadata.json (first) and curve.csv.
void begin_point(const SweepSpec& s, std::size_t index);
/// Writes metadata.json = `metadata` (the curve's io::metadata, or {} for a failed point) plus
/// "sweep_point", atomically: the point's done-marker.
void finish_point(const SweepSpec& s, const PointRecord& r, nlohmann::json metadata);
/// DIR/points/NNNN/zero_force_state.json (warm starts): the state at F = 0 and its solver
/// settings, doubles written so that they read back exactly; written before metadata.json.
void write_zero_force_state(const SweepSpec& s, std::size_t index, const WarmStart& w);
/// The state written by write_zero_force_state; an empty state when there is none.
WarmStart read_zero_force_state(const SweepSpec& s, std::size_t index);
/// The "sweep_point" object of a record.
nlohmann::json record_json(const SweepSpec& s, const PointRecord& r);

} // namespace afm::sim
