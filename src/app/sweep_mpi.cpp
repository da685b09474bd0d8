// The ranks of `afmshell sweep` under mpirun / srun; without MPI, rank 0 of 1.
#include "app/sweep_mpi.hpp"

#include <cstdlib>
#include <initializer_list>
#include <string>
#include <vector>

#ifdef AFM_HAVE_MPI
#include <mpi.h>
#endif

namespace afm::app {
namespace {

/// The launcher's rank count and rank from the environment (OpenMPI's mpirun, MPICH's hydra and
/// srun --mpi=pmi2, srun --mpi=pmix, a plain srun step); 0 where none is set.
int env_int(std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (const char* v = std::getenv(n); v && *v) return std::atoi(v);
  return 0;
}
int launcher_size() { return env_int({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_STEP_NUM_TASKS"}); }
int launcher_rank() { return env_int({"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK", "SLURM_PROCID"}); }

/// Started by an MPI launcher. Why not always MPI_Init: a singleton init of OpenMPI outside mpirun
/// starts its runtime (a fork of orted, a PMIx server, interface probing: ~0.1-1 s, and warnings
/// or a failure in containers without a network), for a plain run that needs none of it.
/// A plain `srun -n N` step of N > 1 tasks counts too: it is refused unless MPI sees the N ranks.
bool launched_by_mpi() {
  for (const char* n : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(n)) return true;
  return env_int({"SLURM_STEP_NUM_TASKS"}) > 1;
}

} // namespace

std::string rank_prefix(const SweepRanks& ranks) {
  return ranks.parallel() ? "rank " + std::to_string(ranks.rank()) + ": " : "";
}

#ifdef AFM_HAVE_MPI

namespace {
int severity(int rc) { return rc == 0 ? 0 : rc == 3 ? 1 : 2; }
} // namespace

SweepRanks::SweepRanks() {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (size_ == 1 && launcher_size() > 1) {
    rank_ = launcher_rank(), size_ = launcher_size();
    refused_ = "launched as " + std::to_string(size_) +
               " tasks that MPI sees as separate worlds of one rank (srun without an MPI plugin? use srun "
               "--mpi=pmix or mpirun), so every task would compute every point; run one `afmshell sweep --shard "
               "i/n` per task instead";
  }
}

SweepRanks::~SweepRanks() {
  if (initialised_) MPI_Finalize();
}

int SweepRanks::agree(int rc) const {
  if (!initialised_) return rc;
  int mine = severity(rc), worst = 0;
  MPI_Allreduce(&mine, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return worst == 0 ? 0 : worst == 1 ? 3 : 2;
}

int SweepRanks::from_lead(int value) const {
  if (initialised_) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

std::size_t SweepRanks::gather(const sim::SweepSpec& s, sim::SweepResult& result) const {
  if (!initialised_) return 0;
  const std::size_t n = result.points.size();
  std::vector<unsigned char> computed(n, 0), by_any(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    computed[i] = !result.points[i].status.empty() && !result.points[i].resumed;
  MPI_Reduce(computed.data(), by_any.data(), static_cast<int>(n), MPI_UNSIGNED_CHAR, MPI_MAX, 0, MPI_COMM_WORLD);
  int threads = 0;
  MPI_Reduce(&result.threads, &threads, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);
  if (rank_ != 0) return 0;
  result.threads = threads;
  result.all_recorded = true;
  result.resumed = 0;
  std::size_t unreadable = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sim::PointRecord& p = result.points[i];
    if (p.status.empty())
      if (auto r = sim::read_point(s, i)) p = std::move(*r);
    if (p.status.empty()) {
      result.all_recorded = false;
      unreadable += by_any[i];
      continue;
    }
    p.resumed = !by_any[i];
    result.resumed += p.resumed;
  }
  return unreadable;
}

#else

SweepRanks::SweepRanks() {
  if (!launched_by_mpi() || launcher_size() <= 1) return;
  rank_ = launcher_rank(), size_ = launcher_size();
  refused_ = "launched as " + std::to_string(size_) +
             " MPI ranks, but this afmshell was built without MPI (AFM_MPI=OFF, or CMake found no MPI; install "
             "libopenmpi-dev and configure again), so every rank would compute every point; run one `afmshell "
             "sweep --shard i/n` per process instead";
}

SweepRanks::~SweepRanks() = default;

int SweepRanks::agree(int rc) const { return rc; }

int SweepRanks::from_lead(int value) const { return value; }

std::size_t SweepRanks::gather(const sim::SweepSpec&, sim::SweepResult&) const { return 0; }

#endif

} // namespace afm::app
