#include "io/asymptotes_writer.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "io/results_writer.hpp"
#include "model/asymptotes.hpp"

namespace afm::io {

namespace as = model::asymptotes;

const std::vector<std::string>& asymptote_columns() {
  static const std::vector<std::string> cols = {"delta_c_m",    "reissner_13b_N",         "pogorelov_14_N",
                                                "cubic_16a_N",  "cubic_16b_N",            "reissner_cubic_17a_N",
                                                "reissner_cubic_17b_N"};
  return cols;
}

void write_asymptotes_csv(const std::string& path, const model::Model& m, const path::ForceCurve& c) {
  std::ostringstream os;
  const auto& cols = asymptote_columns();
  for (size_t i = 0; i < cols.size(); ++i) os << (i ? "," : "") << cols[i];
  os << "\n" << std::setprecision(17);
  const double L = m.scales.length, F = m.scales.force();
  for (const auto& p : c.points) {
    const as::AsymptoteValues v = as::at(m, p.delta_c);
    const double row[] = {v.delta_c * L,      v.reissner_13b * F,       v.pogorelov_14 * F,       v.cubic_16a * F,
                          v.cubic_16b * F,    v.reissner_cubic_17a * F, v.reissner_cubic_17b * F};
    for (size_t i = 0; i < std::size(row); ++i) {
      if (!std::isfinite(row[i])) throw std::runtime_error("refusing to write a non-finite value in " + path);
      os << (i ? "," : "") << row[i];
    }
    os << "\n";
  }
  write_text_atomically(path, os.str());
}

nlohmann::json asymptotes_metadata(const model::Model& m) {
  const double L = m.scales.length, h = as::thickness(m);
  return {{"table", "asymptotes.csv"},
          {"reissner_slope_13b_N_per_m",
           as::reissner_slope_13b(m.bending.kb, m.law.small_strain_youngs()) * m.scales.force() / L},
          {"reissner_end_delta_c_m", 2.0 * as::reissner_range_end(m.bending.kb, 0.1, m.law.small_strain_youngs()) * L},
          {"thickness_10_m", h * L},
          {"buckling_delta_c_15_m", as::buckling_delta_c_15(h) * L},
          {"P0_Pa", m.fluid.P0 * m.scales.pressure()},
          {"cubic_16a", m.fluid.kind == model::FluidKind::Liquid ? "liquid core: the incompressible limit (16b)"
                                                                  : "P0 = PA + 2 gamma / R0"}};
}

} // namespace afm::io
