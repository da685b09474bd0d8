// The sweep's thread pool: every point without a record, one sim::simulate each.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "io/results_writer.hpp"
#include "sim/simulate.hpp"
#include "sim/sweep.hpp"
#include "sim/sweep_record.hpp"
#include "sim/sweep_table.hpp"

namespace afm::sim {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

/// Thrown from the tracer's log callback past --point-timeout; not a std::exception, so no
/// solver's catch of std::exception swallows it.
struct PointTimeout {};

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// One point's curve; with warm starts from `warm` (the predecessor's zero-force state, or an
/// empty one), and its own zero-force state left in `warm` for the successor (written to the
/// point's folder before its done-marker; empty where the point has no contact branch).
PointRecord compute_point(const SweepSpec& s, std::size_t index, nlohmann::json& metadata, WarmStart* warm) {
  PointRecord r;
  r.index = index;
  r.values = s.grid.values(index);
  const auto failed = [&](const std::string& why) {
    PointRecord f;
    f.index = index;
    f.values = r.values;
    f.status = "failed";
    f.reason = why;
    metadata = nlohmann::json::object();
    return f;
  };
  const auto t0 = Clock::now();
  begin_point(s, index);
  try {
    const model::Case c = point_case(s.base, s.grid, index);
    SimulateOptions o;
    o.stop_at_buckling = s.stop_at_buckling;
    if (warm) o.warm_start = warm;
    if (s.point_timeout_s > 0)
      o.log = [&](const std::string&) {
        if (since(t0) > s.point_timeout_s) throw PointTimeout{};
      };
    const SimulatedCurve sim = simulate(c, o);
    r.status = sim.complete ? "complete" : "stopped";
    r.reason = sim.reason;
    r.delta_c_m = sim.delta_c_m;
    r.force_N = sim.force_N;
    r.approach_delta_c_m = sim.approach_delta_c_m;
    r.approach_force_N = sim.approach_force_N;
    r.buckling_delta_c_m = sim.buckling_delta_c_m;
    r.buckling_force_N = sim.buckling_force_N;
    r.warm_started = sim.warm_started;
    if (warm) {
      *warm = sim.zero_force_state();
      if (warm->state.size() > 0) write_zero_force_state(s, index, *warm);
    }
    io::write_curve_csv(point_dir(s, index) + "/curve.csv", sim.model, sim.curve);
    metadata = io::metadata(c, sim.model, sim.curve, io::RunInfo{sim.solver, sim.solver_settings, sim.seconds});
  } catch (const PointTimeout&) {
    if (warm) *warm = WarmStart{};
    r = failed("still solving after --point-timeout " + std::to_string(static_cast<int>(s.point_timeout_s)) + " s");
  } catch (const std::exception& e) {
    if (warm) *warm = WarmStart{};
    r = failed(e.what());
  }
  r.seconds = since(t0);
  return r;
}

} // namespace

void prepare_sweep_dir(const SweepSpec& s, bool resume, bool fresh) {
  const fs::path dir(s.dir), json = dir / "sweep.json";
  std::string held;
  if (std::ifstream f(json); f) {
    try {
      held = nlohmann::json::parse(f).at("identity").get<std::string>();
    } catch (const std::exception&) {
      held = "(unreadable)";
    }
  }
  const std::string mine = sweep_identity(s);
  if (!held.empty() && held != mine && !fresh)
    throw std::invalid_argument("--out " + s.dir + " holds a sweep of another case or grid (sweep.json identity " +
                                held + ", this sweep " + mine + "); pass --fresh to replace it, or choose another --out");
  if (resume && held != mine)
    throw std::invalid_argument("--resume: " + s.dir + " holds no sweep of this case and grid" +
                                (held.empty() ? " (no sweep.json)" : ""));
  std::error_code ec;
  if (fresh) {
    fs::remove_all(dir / "points", ec);
    fs::remove(dir / "sweep.csv", ec);
    fs::remove(json, ec);
  }
  fs::create_directories(dir / "points", ec);
  if (ec) throw std::invalid_argument("--out " + s.dir + ": cannot create " + (dir / "points").string() + ": " + ec.message());
  io::write_text_atomically(json.string(), sweep_json(s, nullptr).dump(2) + "\n");
}

SweepResult run_sweep(const SweepSpec& s, const std::function<void(const SweepProgress&, const PointRecord&)>& on_point) {
  const auto t0 = Clock::now();
  const std::size_t n = s.grid.size();
  SweepResult out;
  out.points.resize(n);
  std::vector<std::size_t> todo;
  std::vector<bool> have(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (auto r = read_point(s, i)) out.points[i] = std::move(*r), have[i] = true, ++out.resumed;
    else if (shard_unit(s, i) % s.shards == s.shard) todo.push_back(i);
  }
  // The threads' units of work: one point each, or with warm starts a chain (the points of one
  // shard unit, in order), so that each point starts from its fixed predecessor.
  std::vector<std::vector<std::size_t>> units;
  for (std::size_t i : todo)
    if (units.empty() || !s.warm_start || shard_unit(s, units.back().back()) != shard_unit(s, i)) units.push_back({i});
    else units.back().push_back(i);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  out.threads = static_cast<int>(std::min<std::size_t>(s.threads > 0 ? static_cast<std::size_t>(s.threads) : hw,
                                                       std::max<std::size_t>(units.size(), 1)));

  std::mutex mutex;
  SweepProgress progress{out.resumed + todo.size(), 0, out.resumed, todo.size(), 0, 0};
  const auto report = [&](const PointRecord& r) { // under `mutex`
    ++progress.finished;
    if (r.status != "complete") ++progress.not_complete;
    progress.elapsed_s = since(t0);
    if (on_point) on_point(progress, r);
  };
  for (std::size_t i = 0; i < n; ++i)
    if (have[i]) report(out.points[i]);

  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};
  std::exception_ptr error;
  const auto worker = [&] {
    for (std::size_t k; !abort && (k = next++) < units.size();) {
      try {
        WarmStart warm; // the predecessor's state: none for a chain's first point
        for (std::size_t i : units[k]) {
          if (abort) break;
          const std::size_t first = shard_unit(s, i) * s.grid.axes.back().values.size();
          if (s.warm_start && i > first && have[i - 1]) warm = read_zero_force_state(s, i - 1);
          nlohmann::json metadata;
          PointRecord r = compute_point(s, i, metadata, s.warm_start ? &warm : nullptr);
          finish_point(s, r, std::move(metadata));
          std::lock_guard<std::mutex> lock(mutex);
          out.points[r.index] = r;
          report(out.points[r.index]);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        abort = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < out.threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  for (std::size_t i = 0; i < n; ++i) {
    if (!out.points[i].status.empty()) continue;
    if (auto r = read_point(s, i)) out.points[i] = std::move(*r), ++out.resumed;
    else out.points[i].index = i, out.points[i].values = s.grid.values(i), out.all_recorded = false;
  }
  out.seconds = since(t0);
  return out;
}

} // namespace afm::sim
