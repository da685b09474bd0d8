// afmshell.curve, import_file, estimate, fit: the library's runs as the commands of the same
// name run them (src/app/*_command.cpp), with numpy arrays and dicts instead of files.
// The GIL is released while the library works.
#include <atomic>
#include <iomanip>
#include <sstream>

#include <pybind11/stl.h>

#include "analysis/deformation_data.hpp"
#include "analysis/diagnose.hpp"
#include "app/usable_cpus.hpp"
#include "analysis/estimate.hpp"
#include "analysis/fit.hpp"
#include "app/data_options.hpp"
#include "app/run_overrides.hpp"
#include "bindings.hpp"
#include "io/force_curve.hpp"
#include "io/import_writer.hpp"
#include "io/results_writer.hpp"
#include "sim/case_keys.hpp"
#include "sim/simulate.hpp"

namespace afm::python {
namespace {

app::RunOverrides overrides(const py::object& points, const py::object& solver, const py::object& integrator,
                            const py::object& tolerance) {
  app::RunOverrides o;
  o.points = option_text(points);
  o.solver = option_text(solver);
  o.integrator = option_text(integrator);
  o.tolerance = option_text(tolerance);
  return o;
}

/// KEY[,KEY...] or a list of keys, checked as `curve --derivatives` checks them.
std::vector<std::string> derivative_keys(const py::object& value, const model::Case& c) {
  std::vector<std::string> keys;
  if (value.is_none()) return keys;
  if (py::isinstance<py::str>(value)) {
    std::stringstream ss(value.cast<std::string>());
    for (std::string k; std::getline(ss, k, ',');) keys.push_back(k);
  } else {
    keys = value.cast<std::vector<std::string>>();
  }
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].empty()) throw std::invalid_argument("--derivatives: an empty key; allowed: KEY[,KEY...] of " + sim::key_list());
    try {
      (void)sim::get_key(c, keys[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--derivatives: " + std::string(e.what()));
    }
    for (std::size_t j = 0; j < i; ++j)
      if (keys[j] == keys[i]) throw std::invalid_argument("--derivatives: " + keys[i] + " is given twice");
  }
  return keys;
}

/// curve.csv's text of one row (io/results_writer.cpp's format_row), to drop a repeated row as it does.
std::string row_text(const std::vector<double>& row) {
  std::ostringstream os;
  os << std::setprecision(10);
  for (std::size_t i = 0; i < row.size(); ++i) os << (i ? "," : "") << row[i];
  return os.str();
}

py::dict curve(const model::Case& c0, const py::object& points, const py::object& max_deformation,
               const py::object& integrator, const py::object& solver, const py::object& derivatives,
               const py::object& tolerance) {
  model::Case c = c0;
  app::apply_overrides(c, overrides(points, solver, integrator, tolerance));
  if (const auto d = quantity(max_deformation, io::Dimension::Length, "max_deformation")) {
    if (!(*d > 0)) throw std::invalid_argument("max_deformation = " + option_text(max_deformation) + ": must be > 0");
    c.run.max_deformation = *d;
  }
  sim::SimulateOptions so;
  so.derivatives = derivative_keys(derivatives, c);
  // Ctrl-C (or any Python signal handler that raises) stops the curve at its next solve: the
  // handlers run at each point of the curve, and their exception is raised once it has stopped.
  std::atomic<bool> interrupted{false};
  so.cancel = &interrupted;
  so.progress = [&interrupted](double) {
    py::gil_scoped_acquire locked;
    if (PyErr_CheckSignals() != 0) interrupted = true;
  };
  sim::SimulatedCurve s;
  {
    py::gil_scoped_release unlocked;
    s = sim::simulate(c, so);
  }
  if (interrupted) throw py::error_already_set();
  std::vector<std::string> names = io::curve_columns();
  const bool with_derivatives = !s.dforce.empty();
  if (with_derivatives)
    for (const auto& k : so.derivatives) names.push_back("dF_d" + k);
  std::vector<std::vector<double>> cols(names.size());
  std::string previous;
  for (std::size_t i = 0; i < s.curve.points.size(); ++i) {
    std::vector<double> row = io::curve_row(s.model, s.curve.points[i]);
    if (with_derivatives)
      for (const auto& d : s.dforce) row.push_back(d[i]);
    std::string text = row_text(row);
    if (text == previous) continue; // the same equilibrium recorded twice, as curve.csv drops it
    previous = std::move(text);
    for (std::size_t k = 0; k < row.size(); ++k) cols[k].push_back(row[k]);
  }
  py::dict out;
  for (std::size_t k = 0; k < names.size(); ++k) out[py::str(names[k])] = to_array(cols[k]);

  nlohmann::json meta = io::metadata(c, s.model, s.curve, io::RunInfo{s.solver, s.solver_settings, s.seconds});
  meta["complete"] = s.complete;
  meta["seconds"] = s.seconds;
  meta["buckling"] = s.buckling_delta_c_m ? nlohmann::json{{"delta_c_m", *s.buckling_delta_c_m}, {"force_N", *s.buckling_force_N}}
                                          : nlohmann::json(nullptr);
  meta["approach"] = {{"delta_c_m", s.approach_delta_c_m}, {"force_N", s.approach_force_N}};
  if (!so.derivatives.empty())
    meta["derivatives"] = {{"keys", so.derivatives},
                           {"error", s.derivative_error.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.derivative_error)}};
  out["metadata"] = to_python(meta);
  return out;
}

/// The command line's DATA options (app/data_options.hpp) from keywords: None is the option left
/// out; a number is SI, a string is read as the command line reads it ("50 nm/V").
app::DataCli data_cli(const py::object& spring_constant, const py::object& sensitivity, const py::object& format,
                      const py::object& contact_point, const py::object& contact_method) {
  app::DataCli d;
  d.spring_constant = option_text(spring_constant);
  d.sensitivity = option_text(sensitivity);
  d.format = option_text(format);
  d.contact_point = option_text(contact_point);
  if (!contact_method.is_none()) d.contact_method = option_text(contact_method);
  return d;
}

io::ImportOptions import_options(const py::object& spring_constant, const py::object& sensitivity, const py::object& format) {
  return app::deformation_options(data_cli(spring_constant, sensitivity, format, py::none(), py::none())).import;
}

py::dict import_file(const std::string& path, const py::object& spring_constant, const py::object& sensitivity,
                     const py::object& format) {
  const io::ImportOptions o = import_options(spring_constant, sensitivity, format);
  io::ForceCurve f;
  {
    py::gil_scoped_release unlocked;
    f = io::read_force_file(path, o);
  }
  py::dict out;
  out["segment"] = py::array_t<int>(static_cast<py::ssize_t>(f.segment.size()), f.segment.data());
  const std::pair<const char*, const std::vector<double>*> cols[] = {
      {"time_s", &f.time}, {"height_piezo_m", &f.height_piezo}, {"height_measured_m", &f.height_measured},
      {"deflection_m", &f.deflection}, {"force_N", &f.force}, {"tip_position_m", &f.tip_position}};
  for (const auto& [name, v] : cols)
    if (!v->empty()) out[name] = to_array(*v);
  // import.json's record; header values are the file's bytes (JPK's are Latin-1): invalid UTF-8
  // replaced as import.json replaces it
  const std::string text = io::import_json(f).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  out["metadata"] = to_python(nlohmann::json::parse(text));
  return out;
}

/// DATA: a path (analysis::read_deformation_data, as the commands read it), a (delta_c, force)
/// pair of arrays [m], [N], or a dict with delta_c_m and force_N (a curve() result).
analysis::DeformationData deformation_data(const py::object& data, const model::Case& c, const py::dict& kw) {
  for (const auto& [k, v] : kw) {
    const std::string key = py::str(k).cast<std::string>();
    if (key != "spring_constant" && key != "sensitivity" && key != "format" && key != "contact_point" &&
        key != "contact_method")
      throw py::type_error("unexpected keyword argument '" + key +
                           "'; DATA takes spring_constant, sensitivity, format, contact_point, contact_method");
  }
  if (py::isinstance<py::str>(data) || py::hasattr(data, "__fspath__")) {
    const auto get = [&](const char* key) { return kw.contains(key) ? py::object(kw[key]) : py::object(py::none()); };
    const analysis::DeformationOptions o = app::deformation_options(
        data_cli(get("spring_constant"), get("sensitivity"), get("format"), get("contact_point"), get("contact_method")));
    const std::string path = py::str(py::module_::import("os").attr("fspath")(data)).cast<std::string>();
    py::gil_scoped_release unlocked;
    return analysis::read_deformation_data(path, c, o);
  }
  analysis::DeformationData d;
  d.source = "<arrays>";
  d.kind = "arrays";
  if (py::isinstance<py::dict>(data)) {
    const py::dict dd = data.cast<py::dict>();
    if (!dd.contains("delta_c_m") || !dd.contains("force_N"))
      throw io::ImportError("data: a dict needs the columns delta_c_m and force_N (as curve() returns)");
    d.delta_c = to_vector(dd["delta_c_m"], "data['delta_c_m']");
    d.force = to_vector(dd["force_N"], "data['force_N']");
  } else {
    const py::sequence pair = data.cast<py::sequence>();
    if (pair.size() != 2) throw io::ImportError("data: must be a path, a (delta_c, force) pair of arrays or a dict");
    d.delta_c = to_vector(pair[0], "data[0] (delta_c, m)");
    d.force = to_vector(pair[1], "data[1] (force, N)");
  }
  if (d.delta_c.size() != d.force.size())
    throw io::ImportError("data: delta_c has " + std::to_string(d.delta_c.size()) + " values, force " +
                          std::to_string(d.force.size()));
  if (d.delta_c.size() < 5)
    throw io::ImportError("data: " + std::to_string(d.delta_c.size()) + " rows; at least 5 are needed");
  for (std::size_t i = 1; i < d.delta_c.size(); ++i)
    if (d.delta_c[i] >= 0 && !(d.delta_c[i] > d.delta_c[i - 1]))
      throw io::ImportError("data: row " + std::to_string(i) + ": delta_c must increase after the contact point");
  return d;
}

py::dict estimate(const py::object& data, const model::Case& c, const std::string& route, const py::kwargs& kw) {
  const analysis::DeformationData d = deformation_data(data, c, kw);
  analysis::EstimateResult r;
  {
    py::gil_scoped_release unlocked;
    r = analysis::estimate(d, c, route);
  }
  // estimate.json's record (app/estimate_command.cpp's estimate_record)
  nlohmann::json j = analysis::estimate_json(r);
  j["route_requested"] = route;
  j["data"] = {{"source", d.source}, {"kind", d.kind}, {"rows", d.delta_c.size()}, {"notes", d.notes},
               {"quantity", "Delta_C: cantilever travel from the contact point, both poles; Delta = Delta_C / 2 per pole"}};
  if (d.spring_constant) j["data"]["spring_constant_N_per_m"] = *d.spring_constant;
  if (!d.contact.is_null()) j["data"]["contact"] = d.contact;
  j["case"] = c.source;
  py::dict out = to_python(j).cast<py::dict>();
  if (r.ok()) out["case"] = py::cast(analysis::apply_estimate(c, r));
  return out;
}

/// Points of each fit curve unless points= says otherwise, as `afmshell fit` (fit_command.cpp).
constexpr int kCurvePoints = 40;

py::dict fit(const py::object& data, const model::Case& c0, const py::object& free, const py::object& range,
             bool fix_contact, int max_iterations, const std::string& start, const std::string& route,
             const std::string& jacobian, const py::object& points, const py::object& solver,
             const py::object& integrator, const py::object& tolerance, const py::kwargs& kw) {
  model::Case c = c0;
  app::apply_overrides(c, overrides(points, solver, integrator, tolerance));
  const analysis::DeformationData d = deformation_data(data, c, kw);
  analysis::FitOptions fo;
  if (py::isinstance<py::str>(free)) {
    std::stringstream ss(free.cast<std::string>());
    for (std::string k; std::getline(ss, k, ',');) fo.free.push_back(k);
  } else {
    fo.free = free.cast<std::vector<std::string>>();
  }
  fo.fit_contact = !fix_contact;
  if (!range.is_none()) fo.range = analysis::parse_range(range.cast<std::string>(), "--range");
  fo.max_iterations = max_iterations;
  fo.start = start;
  fo.route = route;
  fo.curve_points = points.is_none() ? kCurvePoints : c.run.points;
  if (jacobian == "ift") {
    std::vector<std::string> keys;
    for (const auto& k : fo.free) keys.push_back(analysis::free_parameter(c, k).key);
    fo.source = analysis::implicit_derivative_source(keys);
  } else if (jacobian != "fd") {
    throw std::invalid_argument("--jacobian " + jacobian + ": allowed: fd, ift");
  }
  analysis::FitResult r;
  {
    py::gil_scoped_release unlocked;
    r = analysis::fit(d, c, fo);
  }
  nlohmann::json j = analysis::fit_json(r);
  j["case"] = c.source;
  // fit.json's record without seconds (app/fit_command.cpp's describe_run)
  j["data"] = {{"source", d.source}, {"kind", d.kind}, {"rows", d.delta_c.size()}, {"notes", d.notes},
               {"quantity", "Delta_C: cantilever travel from the contact point, both poles (as curve.csv's delta_c_m)"}};
  if (!d.contact.is_null()) j["data"]["contact"] = d.contact;
  j["jacobian"] = jacobian == "ift" ? "implicit-function theorem along the curve (sim::curve_derivatives)"
                                    : "forward differences of whole curves, step 1e-4 in ln|p|";
  j["solver"] = {{"solver", c.run.solver == model::SolverKind::Fem ? "fem" : "shooting"},
                 {"integrator", c.run.integrator}, {"points", fo.curve_points}};
  py::dict out = to_python(j).cast<py::dict>();
  std::vector<double> model_N, residual_N, fitted;
  for (std::size_t i = 0; i < r.delta_c.size(); ++i) {
    const bool has = i < r.model.size() && r.model[i].has_value();
    model_N.push_back(has ? *r.model[i] : std::nan(""));
    residual_N.push_back(has ? r.force[i] - *r.model[i] : std::nan(""));
    fitted.push_back(i < r.fitted_row.size() && r.fitted_row[i] ? 1.0 : 0.0);
  }
  py::dict rows;
  rows["delta_c_m"] = to_array(r.delta_c);
  rows["force_N"] = to_array(r.force);
  rows["model_N"] = to_array(model_N);
  rows["residual_N"] = to_array(residual_N);
  rows["fitted"] = to_array(fitted);
  out["rows"] = rows;
  if (r.stats.n > 0) out["case"] = py::cast(r.fitted);
  return out;
}

std::vector<std::string> key_list_of(const py::object& v) {
  std::vector<std::string> out;
  if (v.is_none()) return out;
  if (!py::isinstance<py::str>(v)) return v.cast<std::vector<std::string>>();
  std::stringstream ss(v.cast<std::string>());
  for (std::string k; std::getline(ss, k, ',');) out.push_back(k);
  return out;
}

py::dict diagnose(const py::object& data, const model::Case& c0, const py::object& free, const py::object& noise,
                  double trusted, const py::object& exclude, bool measurement_only, int points, int max_iterations,
                  const py::object& solver, const py::object& integrator, const py::object& threads,
                  const py::kwargs& kw) {
  model::Case c = c0;
  app::apply_overrides(c, overrides(py::none(), solver, integrator, py::none()));
  const analysis::DeformationData d = deformation_data(data, c, kw);
  analysis::DiagnoseOptions o;
  o.free = key_list_of(free);
  o.noise = quantity(noise, io::Dimension::Force, "--noise");
  o.trusted_fraction = trusted;
  o.exclude = key_list_of(exclude);
  o.physical = !measurement_only;
  o.curve_points = points;
  o.max_iterations = max_iterations;
  o.threads = app::usable_cpus();
  if (!threads.is_none()) {
    const int t = threads.cast<int>();
    if (t < 1 || t > 1024) throw std::invalid_argument("--threads " + std::to_string(t) + ": must be in 1..1024");
    o.threads = t;
  }
  analysis::Diagnosis r;
  {
    py::gil_scoped_release unlocked;
    r = analysis::diagnose(d, c, o);
  }
  // diagnosis.json's record (app/diagnose_command.cpp)
  nlohmann::json j = analysis::diagnosis_json(r);
  j["case"] = c.source;
  j["data"] = {{"source", d.source}, {"kind", d.kind}, {"rows", d.delta_c.size()}, {"notes", d.notes}};
  j["solver"] = {{"solver", c.run.solver == model::SolverKind::Fem ? "fem" : "shooting"},
                 {"integrator", c.run.integrator}, {"points", points}};
  return to_python(j).cast<py::dict>();
}

} // namespace

void bind_runs(py::module_& m) {
  m.def("curve", &curve, py::arg("case"), py::arg("points") = py::none(), py::arg("max_deformation") = py::none(),
        py::arg("integrator") = py::none(), py::arg("solver") = py::none(), py::arg("derivatives") = py::none(),
        py::arg("tolerance") = py::none(),
        "Traces the case's curve as `afmshell curve` does: a dict of numpy arrays named as curve.csv's columns "
        "(dF_d<KEY> with derivatives=) and 'metadata' (metadata.json's record, plus complete, seconds, "
        "buckling, approach).");
  m.def("import_file", &import_file, py::arg("path"), py::arg("spring_constant") = py::none(),
        py::arg("sensitivity") = py::none(), py::arg("format") = py::none(),
        "Reads an instrument file as `afmshell import` does: force_distance.csv's columns as arrays "
        "(those the file carries) and 'metadata' (format, spring constant, sensitivity, segments, header).");
  m.def("estimate", &estimate, py::arg("data"), py::arg("case"), py::arg("route") = "auto",
        "The paper's estimators (`afmshell estimate`): estimate.json's record as a dict, and 'case' with the "
        "estimates set when ok. DATA: a path, a (delta_c, force) pair or a curve() result; for an instrument "
        "file spring_constant=, sensitivity=, format=, contact_method= as keywords.");
  m.def("fit", &fit, py::arg("data"), py::arg("case"), py::arg("free"), py::arg("range") = py::none(),
        py::arg("fix_contact") = false, py::arg("max_iterations") = 50, py::arg("start") = "estimate",
        py::arg("route") = "auto", py::arg("jacobian") = "fd", py::arg("points") = py::none(),
        py::arg("solver") = py::none(), py::arg("integrator") = py::none(), py::arg("tolerance") = py::none(),
        "The full-model fit (`afmshell fit`): fit.json's record as a dict, 'rows' (fit.csv's columns) and "
        "'case' (the fitted case).");
  m.def("diagnose", &diagnose, py::arg("data"), py::arg("case"), py::arg("free") = py::none(),
        py::arg("noise") = py::none(), py::arg("trusted") = 0.3, py::arg("exclude") = py::none(),
        py::arg("measurement_only") = false, py::arg("points") = 40, py::arg("max_iterations") = 30,
        py::arg("solver") = py::none(), py::arg("integrator") = py::none(), py::arg("threads") = py::none(),
        "Where and why the simulation departs from the data (`afmshell diagnose`): diagnosis.json's record; "
        "threads= candidates refitted at once (default: the CPUs the process may use).");
}

} // namespace afm::python
