#pragma once
// `afmshell sweep` under mpirun / srun (docs/sweeps.md, "MPI"): rank r of N computes the
// shard r/N of the points (the shard machinery of sim/sweep.hpp), rank 0 assembles DIR/sweep.csv
// from the records once every rank is done. MPI is initialised only when a launcher started the
// process (its environment says so), so a plain `afmshell sweep` never touches MPI; a build
// without MPI (AFM_MPI=OFF or none found) is rank 0 of 1 and refuses a multi-rank launch.
//
// Every collective below is reached by every rank: the callers catch what a rank throws, and the
// ranks agree on the exit code before going on or stopping, so a failure on one rank never
// leaves the others waiting.
#include <cstddef>
#include <string>

#include "sim/sweep.hpp"

namespace afm::app {

class SweepRanks {
 public:
  /// MPI_Init_thread (MPI_THREAD_FUNNELED: only the main thread calls MPI) when launched by
  /// mpirun/mpiexec/srun and built with MPI; else rank 0 of 1. A launch of several ranks that
  /// cannot split the points (built without MPI, or each rank its own world of 1) is refused:
  /// refused() says why, rank() and size() are the launcher's.
  SweepRanks();
  ~SweepRanks(); ///< MPI_Finalize
  SweepRanks(const SweepRanks&) = delete;
  SweepRanks& operator=(const SweepRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool parallel() const { return size_ > 1; }
  const std::string& refused() const { return refused_; }

  /// Collective: the exit code all ranks take from each rank's own (0 ok, 3 a point stopped or
  /// failed, 2 bad input or an error): the worst, an error before a stopped point.
  int agree(int rc) const;

  /// Collective: rank 0's `value`, on every rank.
  int from_lead(int value) const;

  /// Collective, after every rank's run_sweep: rank 0's `result` gets the points the other ranks
  /// recorded (read from DIR), marked computed by this run when some rank computed them, and
  /// the threads of all ranks; `result.all_recorded` is then true unless points of other
  /// --shard slices are missing. Returns (on rank 0) the points some rank computed that rank 0
  /// cannot read (DIR not on a file system all ranks share). The other ranks' `result` is left
  /// as it is.
  std::size_t gather(const sim::SweepSpec& s, sim::SweepResult& result) const;

 private:
  int rank_ = 0, size_ = 1;
  [[maybe_unused]] bool initialised_ = false; // MPI_Init called (never without MPI)
  std::string refused_;
};

/// "rank r: " when there are several ranks (the prefix of an error message), else "".
std::string rank_prefix(const SweepRanks& ranks);

} // namespace afm::app
