#pragma once
// What `afmshell import` writes: force_distance.csv, import.json and deformation.csv
// (docs/data-import.md). Texts are built first and written by write_text_atomically(), so a
// failed import leaves nothing behind.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/force_curve.hpp"

namespace afm::io {

/// segment,time_s,height_piezo_m,height_measured_m,deflection_m,force_N,tip_position_m; one
/// row per point in file order, empty cells for quantities the file does not carry.
std::string force_distance_csv(const ForceCurve& c);

/// format, source, spring_constant_N_per_m, sensitivity_m_per_V, points, segments
/// [{index, name, points}], columns (present quantities) and header (every key read).
nlohmann::json import_json(const ForceCurve& c);

/// delta_c_m,force_N rows.
std::string deformation_csv(const std::vector<double>& delta_c, const std::vector<double>& force);

} // namespace afm::io
