#pragma once
// A sweep: one force-deformation curve (sim::simulate) per point of a grid over case keys and
// dimensionless groups, computed on a pool of threads, each point recorded in its own folder
// so that an interrupted sweep resumes where it stopped (docs/sweeps.md).
//
// DIR/points/NNNN/ holds point NNNN (grid order, sim/sweep_grid.hpp): curve.csv, then
// metadata.json, written last and atomically, the point's done-marker: the curve's metadata
// (io::metadata) and "sweep_point" (identity, values, status, reason, the contact branch and
// approach at full precision, the buckling point). A folder whose metadata.json carries the
// point's identity is not recomputed. The table (sim/sweep_table.hpp) is built from these
// records alone, so it is the same whether a point was computed now, resumed, or computed on
// another thread.
//
// Thread safety: every point builds its own model and solver (sim::simulate); the solvers keep
// no shared mutable state (one SUNContext per CVODES memory and per KINSOL run, function-local
// statics only for constant tables), so points run concurrently without locks.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "model/case.hpp"
#include "sim/sweep_grid.hpp"

namespace afm::sim {

struct SweepSpec {
  model::Case base;
  /// What makes two runs' base cases the same: the case file's text and the command line's
  /// overrides. A record of another case or grid is recomputed.
  std::string case_identity;
  SweepGrid grid;
  std::vector<double> at_m;  ///< Delta_C [m] at which the table gives F
  int threads = 0;           ///< 0: std::thread::hardware_concurrency()
  double point_timeout_s = 0; ///< > 0: a point still solving after this long fails (checked between solves)
  std::string dir;
  /// This process computes the points with index % shards == shard (a Slurm array task, or
  /// one machine of several sharing DIR); the others are read when recorded.
  std::size_t shard = 0, shards = 1;
  /// End each curve at its buckling event (sim::SimulateOptions::stop_at_buckling): a regime
  /// map needs only whether and where the shell buckles, not the post-buckling branch.
  bool stop_at_buckling = false;
  /// Warm starts (docs/sweeps.md): the points are chained along the last axis, each starting
  /// from its predecessor's zero-force state (DIR/points/NNNN/zero_force_state.json); a chain
  /// is the unit of work of the threads, the shards and the MPI ranks (chain % shards == shard).
  bool warm_start = false;
};

struct PointRecord {
  std::size_t index = 0;
  std::vector<double> values;  ///< one per axis
  std::string status;          ///< "complete", "stopped" (the curve ended early) or "failed" (no curve)
  std::string reason;
  std::vector<double> delta_c_m, force_N;                   ///< contact branch, SI
  std::vector<double> approach_delta_c_m, approach_force_N; ///< approach (Delta_C < 0)
  std::optional<double> buckling_delta_c_m, buckling_force_N;
  double seconds = 0;
  bool resumed = false;        ///< read from DIR, not computed by this run
  bool warm_started = false;   ///< SweepSpec::warm_start: the predecessor's state was used
};

struct SweepProgress {
  std::size_t total = 0;      ///< points this run handles: those recorded and its shard's others
  std::size_t finished = 0;   ///< recorded so far, resumed ones included
  std::size_t resumed = 0;
  std::size_t to_compute = 0; ///< points this run computes
  std::size_t not_complete = 0;
  double elapsed_s = 0;
};

struct SweepResult {
  std::vector<PointRecord> points; ///< grid order; a point of another shard not yet recorded has status ""
  bool all_recorded = true;        ///< every point has a record (the table can be written)
  int threads = 0;
  double seconds = 0;
  std::size_t resumed = 0;
};

/// The identity of the sweep (case and grid) and of one point (case, keys and values): FNV-1a
/// 64-bit hashes, in hex.
std::string sweep_identity(const SweepSpec& s);
std::string point_identity(const SweepSpec& s, std::size_t index);
/// DIR/points/NNNN (at least 4 digits, more for grids of 10000 points and up).
std::string point_dir(const SweepSpec& s, std::size_t index);
/// What a shard takes whole: the point's index, or with warm starts its chain (index / the
/// last axis's size). A process computes the units with unit % shards == shard.
std::size_t shard_unit(const SweepSpec& s, std::size_t index);

/// Readies DIR: when it holds a sweep (sweep.json) of another case or grid, throws
/// std::invalid_argument unless `fresh`; `fresh` removes DIR/points, sweep.csv and sweep.json
/// first; `resume` requires DIR to hold a sweep of this case and grid. Without either flag a
/// sweep of the same case and grid resumes. Writes sweep.json with status "running".
void prepare_sweep_dir(const SweepSpec& s, bool resume, bool fresh);

/// The record of point `index` in DIR when it is complete and carries the point's identity.
std::optional<PointRecord> read_point(const SweepSpec& s, std::size_t index);

/// Runs every point of the shard without a record; `on_point` is called (serialised, from the
/// worker threads) after each point is recorded, and once per resumed point before any is
/// computed. At the end the other shards' points are read again (they may have finished).
/// A point that throws is recorded as failed with the message. Throws only when a record
/// cannot be written (std::runtime_error).
SweepResult run_sweep(const SweepSpec& s,
                      const std::function<void(const SweepProgress&, const PointRecord&)>& on_point = {});

} // namespace afm::sim
