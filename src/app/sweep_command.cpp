// `afmshell sweep`: one curve per point of a grid over case keys and dimensionless groups, on a
// pool of threads; DIR/sweep.csv, DIR/sweep.json, DIR/points/NNNN/ (docs/sweeps.md).
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "app/commands.hpp"
#include "app/usable_cpus.hpp"
#include "app/run_overrides.hpp"
#include "app/sweep_mpi.hpp"
#include "io/case_file.hpp"
#include "io/results_writer.hpp"
#include "io/units.hpp"
#include "model/model.hpp"
#include "sim/sweep.hpp"
#include "sim/sweep_groups.hpp"
#include "sim/sweep_table.hpp"

namespace afm::app {
namespace {

struct SweepOptions {
  std::string case_path, out_dir, at, max_deformation, shard;
  std::vector<std::string> vary;
  RunOverrides run;
  int threads = 0;
  double point_timeout = 0;
  std::string stop_at;
  bool resume = false, fresh = false, quiet = false, verbose = false, warm_start = false;
};

/// --shard i/n, or Slurm's array task (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of
/// SLURM_ARRAY_TASK_COUNT) when the option is absent and those are set; else 0/1.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  std::string t = text, where = "--shard " + text;
  if (t.empty()) {
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    if (!id || !count) return {0, 1};
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    t = std::to_string(std::stoll(id) - (min ? std::stoll(min) : 0)) + "/" + count;
    where = "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT " + t;
  }
  std::size_t i = 0, n = 0;
  char tail = 0;
  if (std::sscanf(t.c_str(), "%zu/%zu%c", &i, &n, &tail) != 2 || n < 1 || i >= n || t[0] == '-')
    throw std::invalid_argument(where + ": expected i/n with 0 <= i < n (shard i of n computes the points with "
                                        "index % n == i)");
  return {i, n};
}

/// The case file's text and every override: what makes two runs' base cases the same.
std::string case_identity(const SweepOptions& o) {
  std::ifstream f(o.case_path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  const RunOverrides& r = o.run;
  return s.str() + "\n--solver " + r.solver + " --integrator " + r.integrator + " --continuation " + r.continuation +
         " --points " + r.points + " --tolerance " + r.tolerance + " --segments " + r.segments + " --elements " +
         r.elements + " --max-deformation " + o.max_deformation;
}

std::string axis_summary(const sim::SweepGrid& g) {
  std::string s;
  for (const auto& a : g.axes) s += (s.empty() ? "" : " x ") + a.key + " " + std::to_string(a.values.size());
  return s;
}

/// One line on stderr, redrawn: points done, failures, time elapsed and left.
void draw_progress(const sim::SweepProgress& p) {
  const std::size_t computed = p.finished - p.resumed;
  char left[32] = "?";
  if (computed > 0)
    std::snprintf(left, sizeof left, "%.0f s",
                  p.elapsed_s / static_cast<double>(computed) * static_cast<double>(p.to_compute - computed));
  std::fprintf(stderr, "\r  %zu/%zu points (%zu resumed, %zu not complete)  %5.1f%%  %6.0f s elapsed, ~%s left   ",
               p.finished, p.total, p.resumed, p.not_complete, 100.0 * static_cast<double>(p.finished) / p.total,
               p.elapsed_s, left);
}

/// The base case and the grid, every point's case checked, the options; the shard of this
/// process: --shard i/n (1 of 1 by default), split again over the N MPI ranks: rank r computes
/// slice i + n r of n N, the points of slice i whose index % (n N) == i + n r.
sim::SweepSpec make_spec(const SweepOptions& o, const SweepRanks& ranks) {
  if (o.resume && o.fresh) throw std::invalid_argument("--resume and --fresh exclude each other");
  sim::SweepSpec s;
  s.base = io::read_case(o.case_path);
  apply_overrides(s.base, o.run);
  if (!o.max_deformation.empty()) {
    const double d = io::parse_quantity(o.max_deformation, io::Dimension::Length, "--max-deformation");
    if (!(d > 0)) throw std::invalid_argument("--max-deformation " + o.max_deformation + ": must be > 0");
    s.base.run.max_deformation = d;
  }
  model::make_model(s.base);
  std::vector<sim::SweepAxis> axes;
  for (const std::string& v : o.vary) axes.push_back(sim::parse_axis(v));
  s.grid = sim::make_grid(std::move(axes), s.base);
  for (std::size_t i = 0; i < s.grid.size(); ++i) model::make_model(sim::point_case(s.base, s.grid, i));
  s.at_m = sim::parse_at_list(o.at);
  s.threads = o.threads > 0 ? o.threads : usable_cpus();
  s.point_timeout_s = o.point_timeout;
  if (!o.stop_at.empty() && o.stop_at != "buckling" && o.stop_at != "max_deformation")
    throw std::invalid_argument("--stop-at " + o.stop_at + ": expected buckling or max_deformation");
  s.stop_at_buckling = o.stop_at == "buckling";
  s.warm_start = o.warm_start;
  s.case_identity = case_identity(o);
  s.dir = o.out_dir.empty() ? "out/" + s.base.name + "-sweep" : o.out_dir;
  std::tie(s.shard, s.shards) = parse_shard(o.shard);
  if (s.warm_start && s.grid.axes.back().values.size() < 2)
    throw std::invalid_argument("--warm-start: the last --vary axis has one value, so no point has a predecessor; "
                                "put an axis of 2 or more values last");
  const auto rank = static_cast<std::size_t>(ranks.rank()), size = static_cast<std::size_t>(ranks.size());
  s.shard += s.shards * rank;
  s.shards *= size;
  return s;
}

void print_header(const sim::SweepSpec& s, const SweepRanks& ranks) {
  std::printf("afmshell sweep: %s, %zu points (%s, grid order: first axis slowest), max_deformation %.4g nm, "
              "%d points per curve, %s integrator\n",
              s.base.name.c_str(), s.grid.size(), axis_summary(s.grid).c_str(), s.base.run.max_deformation * 1e9,
              s.base.run.points, s.base.run.integrator.c_str());
  for (const auto& a : s.grid.axes)
    if (a.group) std::printf("  %s\n", sim::group_statement(s.base, a.key).c_str());
  if (s.stop_at_buckling) std::printf("  each curve ends at its buckling event (--stop-at buckling)\n");
  if (s.warm_start)
    std::printf("  warm starts: chains of %zu points along %s, each from its predecessor's zero-force state; shards "
                "and ranks take whole chains\n",
                s.grid.axes.back().values.size(), s.grid.axes.back().key.c_str());
  const std::size_t size = static_cast<std::size_t>(ranks.size()), slices = s.shards / size;
  const char* unit = s.warm_start ? "the chains with chain index" : "the points with index";
  if (slices > 1)
    std::printf("  shard %zu of %zu: %s %% %zu == %zu\n", s.shard % slices, slices, unit, slices,
                s.shard % slices);
  if (ranks.parallel() && s.threads > usable_cpus())
    std::printf("  note: --threads %d but rank 0 may run on %d CPU%s (the launcher's binding): add --bind-to none "
                "or --map-by slot:PE=%d to mpirun\n",
                s.threads, usable_cpus(), usable_cpus() == 1 ? "" : "s", s.threads);
  if (ranks.parallel() && slices == 1)
    std::printf("  %zu MPI ranks: rank r computes %s %% %zu == r; rank 0 writes the table\n", size, unit,
                size);
  else if (ranks.parallel())
    std::printf("  %zu MPI ranks: rank r computes %s %% %zu == %zu + %zu r\n", size, unit, s.shards,
                s.shard % slices, slices);
}

/// Rank 0 (or the one process) once every rank's points are recorded: the table, the summary.
int report(const SweepOptions& o, const sim::SweepSpec& s, const sim::SweepResult& result, const SweepRanks& ranks,
           std::size_t unreadable) {
  if (unreadable > 0)
    throw std::invalid_argument("--out " + s.dir + ": rank 0 cannot read " + std::to_string(unreadable) +
                                " point records the other ranks wrote; DIR must be on a file system every rank "
                                "shares (its points stay there: run the same command on one machine to finish)");
  std::size_t complete = 0, stopped = 0, failed = 0, missing = 0;
  for (const auto& r : result.points)
    (r.status.empty() ? missing : r.status == "complete" ? complete : r.status == "stopped" ? stopped : failed)++;
  if (!result.all_recorded) {
    const std::size_t slices = s.shards / static_cast<std::size_t>(ranks.size());
    if (!o.quiet)
      std::printf("  shard %zu/%zu done: %zu complete, %zu stopped early, %zu failed, %zu points of other shards not "
                  "recorded yet; the shard that finishes last writes %s/sweep.csv (or run the command again without "
                  "--shard)\n",
                  s.shard % slices, slices, complete, stopped, failed, missing, s.dir.c_str());
    return stopped + failed == 0 ? 0 : 3;
  }
  sim::write_sweep(s, result);

  if (!o.quiet) {
    const std::size_t computed = result.points.size() - result.resumed;
    const std::string where = ranks.parallel() ? std::to_string(ranks.size()) + " MPI ranks, " +
                                                     std::to_string(result.threads) + " threads in all"
                                               : std::to_string(result.threads) +
                                                     (result.threads == 1 ? " thread" : " threads");
    std::printf("  %zu complete, %zu stopped early, %zu failed; %zu computed in %.1f s on %s (%.2f points/s), "
                "%zu resumed\n",
                complete, stopped, failed, computed, result.seconds, where.c_str(),
                result.seconds > 0 ? computed / result.seconds : 0.0, result.resumed);
    std::printf("  wrote %s/sweep.csv, sweep.json, points/\n", s.dir.c_str());
  }
  return complete == result.points.size() ? 0 : 3;
}

/// fn()'s exit code; an exception's message on stderr (with the rank under MPI) and 2, as main()
/// does for one process. With `error`, the message goes there instead.
template <class F>
int guarded(const SweepRanks& ranks, F&& fn, std::string* error = nullptr) {
  try {
    return fn();
  } catch (const std::exception& e) {
    const std::string message = "afmshell: error: " + rank_prefix(ranks) + e.what() + "\n";
    if (error) *error = message;
    else std::fputs(message.c_str(), stderr);
    return 2;
  }
}

/// Every rank goes through the same agree() calls, whatever threw where (sweep_mpi.hpp).
int run_sweep_command(const SweepOptions& o) {
  const SweepRanks ranks;
  const bool lead = ranks.rank() == 0;
  if (!ranks.refused().empty()) {
    if (lead) std::fprintf(stderr, "afmshell: error: %s\n", ranks.refused().c_str());
    return 2;
  }
  const bool quiet = o.quiet || !lead;
  // bad input is the same on every rank: said once, by rank 0, unless it is another rank's own
  sim::SweepSpec s;
  std::string error;
  const int read = guarded(ranks, [&] { return s = make_spec(o, ranks), 0; }, &error);
  const int lead_read = ranks.from_lead(read);
  if (!error.empty() && (lead || lead_read == 0)) std::fputs(error.c_str(), stderr);
  if (const int rc = ranks.agree(read)) return rc;
  if (!quiet) print_header(s, ranks);
  if (const int rc = ranks.agree(lead ? guarded(ranks, [&] { return sim::prepare_sweep_dir(s, o.resume, o.fresh), 0; })
                                      : 0))
    return rc;

  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = !quiet && isatty(STDERR_FILENO);
  bool drawn = false;
  const auto on_point = [&](const sim::SweepProgress& p, const sim::PointRecord& r) {
    if (o.verbose && !quiet && !r.resumed) {
      if (drawn) std::fprintf(stderr, "\n");
      std::fprintf(stderr, "  point %zu: %s%s%s (%.1f s)\n", r.index, r.status.c_str(), r.reason.empty() ? "" : ": ",
                   io::finite_text(r.reason).c_str(), r.seconds);
    }
    if (tty) draw_progress(p), drawn = true;
  };
  sim::SweepResult result;
  const int ran = guarded(ranks, [&] { return result = sim::run_sweep(s, on_point), 0; });
  if (drawn) std::fprintf(stderr, "\n");
  if (const int rc = ranks.agree(ran)) return rc;
  const std::size_t unreadable = ranks.gather(s, result);
  if (ranks.parallel())
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const sim::SweepSpec& spec = s;
  return ranks.agree(lead ? guarded(ranks, [&] { return report(o, spec, result, ranks, unreadable); }) : 0);
}

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "Trace one curve per point of a grid over case keys or dimensionless groups, in parallel: writes "
      "DIR/sweep.csv (one row per point in grid order: values, status, buckling point, regime sequence, linear "
      "slope, F at --at), DIR/sweep.json and DIR/points/NNNN/{curve.csv,metadata.json}. A sweep of the same case "
      "and grid in DIR resumes. Exit code 0 every point complete, 2 bad input, 3 when a point stopped early or "
      "failed (its row says why).");
  sub->add_option("case", o->case_path, "case file (TOML, SI units; see cases/)")->required()->check(CLI::ExistingFile);
  sub->add_option("--vary", o->vary,
                  "KEY=START:STOP:N (linear), KEY=START:STOP:N:log, or KEY=v1,v2,...; values with units (\"50 nm\") "
                  "or SI. KEY: a case key (radius, youngs_modulus, thickness, area_dilatation_modulus, "
                  "bending_modulus, poisson_ratio, ambient_pressure, w0, cantilever.w0, delta_a, ...) or a "
                  "dimensionless group (kb_hat, PA_hat, W0_hat, gamma_hat, dA_hat, A_hat; solved for one case input, "
                  "chi and R0 held). Repeat for more axes.")
      ->required()
      ->allow_extra_args(false)
      ->take_all();
  sub->add_option("--threads,-j", o->threads, "worker threads (default: the CPUs this process may run on: the hardware threads, or the "
                  "CPUs Slurm or mpirun bound it to)")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--at", o->at, "Delta_C values at which the table gives F, e.g. 50nm,100nm");
  sub->add_option("--out,-o", o->out_dir, "output directory (default out/<case name>-sweep)");
  sub->add_flag("--resume", o->resume, "require DIR to hold a sweep of this case and grid, and finish it");
  sub->add_flag("--fresh", o->fresh, "remove DIR's points/, sweep.csv and sweep.json first and compute every point");
  sub->add_option("--max-deformation", o->max_deformation, "override [run] max_deformation, e.g. \"300 nm\"");
  sub->add_option("--solver", o->run.solver, "override [run] solver: shooting | fem");
  sub->add_option("--integrator", o->run.integrator, "override [run] integrator: cvodes | odeint");
  sub->add_option("--continuation", o->run.continuation, "override [run] continuation: natural | arclength");
  sub->add_option("--points", o->run.points, "override [run] points (per curve, 2..100000)");
  sub->add_option("--tolerance", o->run.tolerance, "override [run] tolerance");
  sub->add_option("--segments", o->run.segments, "override [run] segments");
  sub->add_option("--elements", o->run.elements, "FEM elements (solver fem)");
  sub->add_option("--point-timeout", o->point_timeout,
                  "seconds after which a point still solving fails (checked between solves; 0 = none, the default, "
                  "which keeps the table independent of the machine's load)")
      ->check(CLI::Range(0.0, 1e7));
  sub->add_option("--shard", o->shard,
                  "i/n: compute only the points with index % n == i, into the shared DIR (Slurm job arrays: "
                  "defaults to SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN / SLURM_ARRAY_TASK_COUNT when set); the "
                  "shard that finishes last, or a run without --shard, writes sweep.csv from the records");
  sub->add_option("--stop-at", o->stop_at,
                  "buckling: end each curve at its buckling event (no post-buckling branch; enough for a regime map); "
                  "max_deformation (the default): trace to --max-deformation");
  sub->add_flag("--warm-start", o->warm_start,
                "chain the points along the last --vary axis: each starts from its predecessor's zero-force state "
                "instead of the approach from the sphere (a chain is the unit of the threads, shards and MPI ranks, "
                "so the table still does not depend on them)");
  sub->add_flag("--quiet,-q", o->quiet, "print nothing but errors");
  sub->add_flag("--verbose,-v", o->verbose, "one line per computed point on stderr");
  sub->callback([o]() {
    const int rc = run_sweep_command(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

} // namespace

const bool registered = register_command(70, add_sweep_command);

} // namespace afm::app
