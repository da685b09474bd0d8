#include "app/data_options.hpp"

#include "io/import_text.hpp"
#include "io/units.hpp"

namespace afm::app {
double parse_sensitivity(const std::string& text) {
  const std::string_view t = io::detail::trim(text);
  const std::pair<const char*, double> units[] = {{"nm/V", 1e-9}, {"um/V", 1e-6}, {"m/V", 1.0}};
  for (const auto& [sym, si] : units) {
    const std::string_view s(sym);
    if (t.size() > s.size() && t.ends_with(s))
      if (auto v = io::detail::try_number(t.substr(0, t.size() - s.size())); v && *v > 0) return *v * si;
  }
  if (auto v = io::detail::try_number(t); v && *v > 0) return *v;
  throw std::invalid_argument("--sensitivity " + text + ": allowed: a number > 0 in m/V, or with nm/V, um/V, m/V");
}


void add_data_options(CLI::App* sub, const std::shared_ptr<DataCli>& o) {
  sub->add_option("--spring-constant", o->spring_constant,
                  "instrument file: cantilever spring constant, N/m (\"0.05 N/m\" or 0.05); overrides the file's");
  sub->add_option("--sensitivity", o->sensitivity,
                  "instrument file: deflection sensitivity (InvOLS), m/V (\"50 nm/V\" or 5e-8); overrides the file's");
  sub->add_option("--format", o->format, "instrument file: tab | jpk-force | jpk-txt | workshop | ntmdt | plain (default: detected)");
  sub->add_option("--contact-point", o->contact_point,
                  "instrument file: contact point as a height of the approach (\"3.2 um\"), instead of the search");
  sub->add_option("--contact-method", o->contact_method,
                  "instrument file: auto (zero-force for an attractive-repulsive case, else fit) | fit | zero-force");
}

analysis::DeformationOptions deformation_options(const DataCli& o) {
  analysis::DeformationOptions d;
  d.import.format = o.format;
  if (!o.spring_constant.empty()) {
    d.import.spring_constant = io::parse_quantity(o.spring_constant, io::Dimension::Tension, "--spring-constant");
    if (!(*d.import.spring_constant > 0))
      throw std::invalid_argument("--spring-constant " + o.spring_constant + ": allowed: > 0 (N/m)");
  }
  if (!o.sensitivity.empty()) d.import.sensitivity = parse_sensitivity(o.sensitivity);
  if (!o.contact_point.empty())
    d.contact_height = io::parse_quantity(o.contact_point, io::Dimension::Length, "--contact-point");
  d.contact_method = o.contact_method;
  return d;
}

} // namespace afm::app
