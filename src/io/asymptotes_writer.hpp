#pragma once
// The analytic laws (model/asymptotes.hpp) at a curve's points, in SI, for the plots and the
// reproduction script: asymptotes.csv (one row per row of curve.csv, the same Delta_C) and the
// curve-independent numbers for metadata.json's "asymptotes".
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "model/model.hpp"
#include "path/continuation.hpp"

namespace afm::io {

/// Column names of asymptotes.csv.
const std::vector<std::string>& asymptote_columns();
/// Writes asymptotes.csv: Delta_C and eqns (13b), (14), (16a), (16b), (17a), (17b) in N.
void write_asymptotes_csv(const std::string& path, const model::Model& m, const path::ForceCurve& c);
/// The numbers that do not depend on Delta_C: the Reissner slope (13b) [N/m], the Delta_C at
/// which (16b) reaches 10 % of (13b) [m], the thickness of eqn (10) [m] (equivalent for a lipid
/// shell), the buckling travel of eqn (15) [m], P0 [Pa].
nlohmann::json asymptotes_metadata(const model::Model& m);

} // namespace afm::io
