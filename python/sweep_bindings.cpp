// afmshell.sweep: the library's sweep (sim/sweep.hpp) as `afmshell sweep` runs it
// (src/app/sweep_command.cpp), its table (sim/sweep_table.hpp) returned as numpy arrays.
// The points are solved on the sweep's own thread pool with the GIL released.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include <pybind11/stl.h>

#include "app/run_overrides.hpp"
#include "bindings.hpp"
#include "io/results_writer.hpp"
#include "model/model.hpp"
#include "sim/sweep.hpp"
#include "sim/sweep_table.hpp"

namespace afm::python {
namespace fs = std::filesystem;
namespace {

/// `--vary` texts: one string or a list of them.
std::vector<std::string> texts(const py::object& v) {
  if (py::isinstance<py::str>(v)) return {v.cast<std::string>()};
  return v.cast<std::vector<std::string>>();
}

/// `--at`: "50nm,100nm" as on the command line, one length, or a list of lengths (SI or strings).
std::vector<double> at_values(const py::object& at) {
  std::vector<double> out;
  if (at.is_none()) return out;
  if (py::isinstance<py::str>(at)) return sim::parse_at_list(at.cast<std::string>());
  if (!py::isinstance<py::sequence>(at)) return {*quantity(at, io::Dimension::Length, "--at")};
  for (const py::handle& v : at.cast<py::sequence>()) out.push_back(*quantity(v, io::Dimension::Length, "--at"));
  return out;
}

/// What makes two runs' base cases the same (SweepSpec::case_identity): the case as
/// sweep.json records it, with the solver's settings.
std::string case_identity(const model::Case& c) {
  nlohmann::json j = io::metadata(c, model::make_model(c), path::ForceCurve{}, io::RunInfo{})["case"];
  j["run"]["integrator"] = c.run.integrator;
  j["run"]["solver"] = c.run.solver == model::SolverKind::Fem ? "fem" : "shooting";
  j["run"]["tolerance"] = c.run.tolerance;
  j["run"]["segments"] = c.run.segments;
  j["run"]["max_force"] = c.run.max_force ? nlohmann::json(*c.run.max_force) : nlohmann::json(nullptr);
  return "python " + j.dump();
}

/// A folder under the system's temporary directory, removed when the sweep returns.
struct ScratchDir {
  std::string path;
  ScratchDir() {
    std::string t = (fs::temp_directory_path() / "afmshell-sweep-XXXXXX").string();
    if (!mkdtemp(t.data())) throw std::runtime_error("sweep: cannot create a temporary folder " + t);
    path = t;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

/// Thrown from the sweep's progress callback when a Python signal handler raised.
struct Interrupted {};

std::string unquoted(const std::string& cell) {
  if (cell.size() < 2 || cell.front() != '"') return cell;
  std::string out;
  for (std::size_t i = 1; i + 1 < cell.size(); ++i) {
    out += cell[i];
    if (cell[i] == '"') ++i; // "" is one quote
  }
  return out;
}

/// sweep.csv's table as columns: text columns as lists of str, counts as int64, the rest
/// float64 with NaN for an empty cell (no value).
py::dict table(const sim::SweepSpec& s, const sim::SweepResult& r) {
  const std::vector<std::string> header = sim::sweep_header(s);
  std::vector<std::vector<std::string>> cells(header.size());
  for (const sim::PointRecord& p : r.points) {
    const std::vector<std::string> row = sim::sweep_row(s, p);
    for (std::size_t k = 0; k < header.size(); ++k) cells[k].push_back(row[k]);
  }
  py::dict out;
  for (std::size_t k = 0; k < header.size(); ++k) {
    const std::string& name = header[k];
    if (name == "status" || name == "reason" || name == "regime") {
      py::list l;
      for (const auto& c : cells[k]) l.append(unquoted(c));
      out[py::str(name)] = l;
    } else if (name == "point" || name == "points") {
      py::array_t<long long> a(static_cast<py::ssize_t>(cells[k].size()));
      for (std::size_t i = 0; i < cells[k].size(); ++i) a.mutable_data()[i] = std::stoll(cells[k][i]);
      out[py::str(name)] = a;
    } else {
      std::vector<double> v;
      for (const auto& c : cells[k]) v.push_back(c.empty() ? std::nan("") : std::strtod(c.c_str(), nullptr));
      out[py::str(name)] = to_array(v);
    }
  }
  return out;
}

py::dict sweep(const model::Case& c0, const py::object& vary, const py::object& at, const py::object& threads,
               const py::object& out, bool resume, bool fresh, const py::object& max_deformation,
               const py::object& points, const py::object& solver, const py::object& integrator,
               const py::object& continuation, const py::object& tolerance, const py::object& segments,
               double point_timeout) {
  if (resume && fresh) throw std::invalid_argument("--resume and --fresh exclude each other");
  sim::SweepSpec s;
  s.base = c0;
  app::RunOverrides o;
  o.points = option_text(points);
  o.solver = option_text(solver);
  o.integrator = option_text(integrator);
  o.continuation = option_text(continuation);
  o.tolerance = option_text(tolerance);
  o.segments = option_text(segments);
  app::apply_overrides(s.base, o);
  if (const auto d = quantity(max_deformation, io::Dimension::Length, "--max-deformation")) {
    if (!(*d > 0)) throw std::invalid_argument("--max-deformation " + option_text(max_deformation) + ": must be > 0");
    s.base.run.max_deformation = *d;
  }
  model::make_model(s.base);
  std::vector<sim::SweepAxis> axes;
  for (const std::string& v : texts(vary)) axes.push_back(sim::parse_axis(v));
  s.grid = sim::make_grid(std::move(axes), s.base);
  for (std::size_t i = 0; i < s.grid.size(); ++i) model::make_model(sim::point_case(s.base, s.grid, i));
  s.at_m = at_values(at);
  if (!threads.is_none()) {
    const int t = threads.cast<int>();
    if (t < 1 || t > 1024) throw std::invalid_argument("--threads " + std::to_string(t) + ": must be in 1..1024");
    s.threads = t;
  }
  if (!(point_timeout >= 0 && point_timeout <= 1e7))
    throw std::invalid_argument("--point-timeout " + std::to_string(point_timeout) + ": must be in 0..1e7");
  s.point_timeout_s = point_timeout;
  s.case_identity = case_identity(s.base);
  std::optional<ScratchDir> scratch;
  if (out.is_none()) scratch.emplace();
  s.dir = scratch ? scratch->path : py::str(py::module_::import("os").attr("fspath")(out)).cast<std::string>();

  std::atomic<bool> interrupted{false};
  sim::SweepResult r;
  try {
    py::gil_scoped_release unlocked;
    sim::prepare_sweep_dir(s, resume, fresh || scratch.has_value());
    r = sim::run_sweep(s, [&interrupted](const sim::SweepProgress&, const sim::PointRecord&) {
      py::gil_scoped_acquire locked;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        throw Interrupted{};
      }
    });
    if (!scratch) sim::write_sweep(s, r);
  } catch (const Interrupted&) {
  }
  if (interrupted) throw py::error_already_set();

  py::dict result = table(s, r);
  py::list curves;
  for (const sim::PointRecord& p : r.points) {
    py::dict d;
    d["delta_c_m"] = to_array(p.delta_c_m);
    d["force_N"] = to_array(p.force_N);
    d["approach_delta_c_m"] = to_array(p.approach_delta_c_m);
    d["approach_force_N"] = to_array(p.approach_force_N);
    d["seconds"] = p.seconds;
    curves.append(d);
  }
  result["curves"] = curves;
  nlohmann::json meta = sim::sweep_json(s, &r);
  meta["dir"] = scratch ? nlohmann::json(nullptr) : nlohmann::json(s.dir);
  result["metadata"] = to_python(meta);
  return result;
}

} // namespace

void bind_sweep(py::module_& m) {
  m.def("sweep", &sweep, py::arg("case"), py::arg("vary"), py::arg("at") = py::none(), py::arg("threads") = py::none(),
        py::arg("out") = py::none(), py::arg("resume") = false, py::arg("fresh") = false,
        py::arg("max_deformation") = py::none(), py::arg("points") = py::none(), py::arg("solver") = py::none(),
        py::arg("integrator") = py::none(), py::arg("continuation") = py::none(), py::arg("tolerance") = py::none(),
        py::arg("segments") = py::none(), py::arg("point_timeout") = 0.0,
        "One curve per point of a grid (`afmshell sweep`): vary='KEY=START:STOP:N[:log]' or 'KEY=v1,v2' (or a "
        "list of them, one per axis), at='50nm,100nm' (or a list of lengths). Returns sweep.csv's columns "
        "(numbers as float64 arrays, NaN where the cell is empty; point, points as int64; status, reason, regime as "
        "lists of str), 'curves' (each point's contact branch and approach, SI) and 'metadata' (sweep.json's "
        "record). out=DIR keeps the points' folders, sweep.csv and sweep.json there (and resumes a sweep of the "
        "same case and grid, as the command line does); without it they go to a temporary folder, removed after.");
}

} // namespace afm::python
