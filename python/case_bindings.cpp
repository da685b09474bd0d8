// afmshell.Case: a case file read by io::read_case / io::parse_case (every check of the case
// file applies), its numeric keys by the case file's names (sim/case_keys.hpp).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "io/case_file.hpp"
#include "model/case.hpp"
#include "sim/case_keys.hpp"

namespace afm::python {

void bind_case(py::module_& m) {
  py::class_<model::Case>(m, "Case", "One experiment: a case file read and checked (docs/case-files.md).")
      .def_static("from_file", &io::read_case, py::arg("path"), "Reads and checks the case file at `path`.")
      .def_static(
          "from_toml", [](const std::string& text, const std::string& source) { return io::parse_case(text, source); },
          py::arg("text"), py::arg("source") = "<string>.toml",
          "Parses the TOML text of a case file; `source` names it in messages and gives the default name.")
      .def_readwrite("name", &model::Case::name)
      .def_readonly("source", &model::Case::source)
      .def(
          "get", [](const model::Case& c, const std::string& key) { return sim::get_key(c, key); }, py::arg("key"),
          "The key's SI value (sim::get_key): radius, youngs_modulus, cantilever.w0, w0, ...")
      .def(
          "set",
          [](model::Case& c, const std::string& key, const py::object& value) {
            const sim::CaseKey& k = sim::find_key(key);
            sim::set_key(c, key, *quantity(value, k.dimension, key));
          },
          py::arg("key"), py::arg("value"),
          "Sets the key to a number in SI or a quantity string (\"2 um\"); the case file's sign rules apply.")
      .def(
          "keys",
          [](const model::Case& c) {
            std::vector<std::string> out;
            for (const auto& k : sim::case_keys())
              if (sim::key_applies(c, k.name)) out.push_back(k.name);
            return out;
          },
          "The canonical keys that apply to this case.")
      .def("copy", [](const model::Case& c) { return c; })
      .def("__copy__", [](const model::Case& c) { return c; })
      .def("__deepcopy__", [](const model::Case& c, const py::dict&) { return c; }, py::arg("memo"))
      .def("__repr__", [](const model::Case& c) { return "<afmshell.Case " + c.name + " from " + c.source + ">"; });

  m.def(
      "case_keys",
      [] {
        py::list out;
        for (const auto& k : sim::case_keys()) {
          py::dict d;
          d["name"] = k.name;
          d["meaning"] = k.meaning;
          out.append(d);
        }
        return out;
      },
      "Every key Case.get/set, curve(derivatives=...) and fit(free=...) know.");
}

} // namespace afm::python
