#pragma once
// Shared pieces of the Python module afmshell (docs/python.md): conversions between the
// library's values and Python's, and the functions each binding file registers.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "io/units.hpp"

namespace afm::python {

namespace py = pybind11;

/// A json value as plain Python (dict, list, float, int, str, bool, None).
py::object to_python(const nlohmann::json& j);

/// A copy of `v` as a 1-D float64 array.
py::array_t<double> to_array(const std::vector<double>& v);

/// A float64 1-D array's values; `what` names the argument in the DataError.
std::vector<double> to_vector(const py::handle& a, const std::string& what);

/// None -> nullopt; a number -> SI as given; a string -> io::parse_quantity(text, d, key), so
/// "0.05 N/m" and "50 nm" are read as on the command line.
std::optional<double> quantity(const py::handle& value, io::Dimension d, const std::string& key);

/// None -> ""; str -> itself; anything else -> str(value) (points=40 reads as "40").
std::string option_text(const py::handle& value);

void bind_case(py::module_& m);
void bind_runs(py::module_& m);
void bind_sweep(py::module_& m);

} // namespace afm::python
