// The compiled part of the Python package afmshell (python/afmshell/__init__.py wraps it):
// the exceptions, the conversions, and the module's definition. docs/python.md.
#include <cmath>
#include <stdexcept>

#include "bindings.hpp"
#include "io/force_curve.hpp"

namespace afm::python {

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
  case nlohmann::json::value_t::null: return py::none();
  case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
  case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
  case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
  case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
  case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
  case nlohmann::json::value_t::array: {
    py::list l;
    for (const auto& e : j) l.append(to_python(e));
    return l;
  }
  case nlohmann::json::value_t::object: {
    py::dict d;
    for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
    return d;
  }
  default: return py::none();
  }
}

py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

std::vector<double> to_vector(const py::handle& h, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a || a.ndim() != 1) throw io::ImportError(what + ": must be a 1-D array of numbers");
  std::vector<double> v(a.data(), a.data() + a.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw io::ImportError(what + "[" + std::to_string(i) + "]: not a finite number");
  return v;
}

std::optional<double> quantity(const py::handle& value, io::Dimension d, const std::string& key) {
  if (value.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(value)) return io::parse_quantity(value.cast<std::string>(), d, key);
  const double x = value.cast<double>();
  if (!std::isfinite(x)) throw std::invalid_argument(key + " = " + py::str(value).cast<std::string>() + ": must be a finite number");
  return x;
}

std::string option_text(const py::handle& value) {
  if (value.is_none()) return "";
  return py::str(value).cast<std::string>();
}

} // namespace afm::python

PYBIND11_MODULE(_afmshell, m) {
  namespace py = pybind11;
  using namespace afm::python;
  m.doc() = "afmshell: force-deformation curves of thin shells under an AFM tip (docs/python.md)";

  static py::exception<afm::io::ImportError> data_error(m, "DataError", PyExc_ValueError);
  static py::exception<std::invalid_argument> case_error(m, "CaseError", PyExc_ValueError);
  static py::exception<std::runtime_error> solver_error(m, "SolverError", PyExc_RuntimeError);
  // io::ImportError is a std::invalid_argument: the more specific type is caught first.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw; // pybind11's own (cast_error, ...) to its translator
    } catch (const afm::io::ImportError& e) {
      data_error(e.what());
    } catch (const std::invalid_argument& e) {
      case_error(e.what());
    } catch (const std::runtime_error& e) {
      solver_error(e.what());
    }
  });

  bind_case(m);
  bind_runs(m);
  bind_sweep(m);
}
