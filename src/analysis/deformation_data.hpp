#pragma once
// DATA for `estimate`, `fit` and `diagnose` (issue 11 item 5): a measured force-deformation
// curve (Delta_C, F) in SI, from either
//  - a two-column CSV/TSV: first column Delta_C (cantilever travel from the contact point with
//    the deflection removed, both poles, as curve.csv's delta_c_m), second the force; any
//    header names, units from the suffixes import knows (`_m`, `_nm`, `(nm)`, `_N`, `_nN`,
//    `(nN)`; without a unit SI is assumed and said in `notes`), `#` comment lines skipped;
//  - any instrument file `afmshell import` reads: then import, baseline and contact point run
//    first, with the case deciding the contact method as `import --case` does.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "analysis/contact_point.hpp"
#include "io/force_curve.hpp"
#include "model/case.hpp"

namespace afm::analysis {

struct DeformationOptions {
  io::ImportOptions import;               ///< spring constant, sensitivity, format of an instrument file
  std::optional<double> contact_height;   ///< [m], an instrument file's contact point (skips the search)
  std::string contact_method = "auto";    ///< auto | fit | zero-force (ContactMethod)
};

struct DeformationData {
  std::string source;                  ///< the path as given
  std::string kind;                    ///< "deformation-csv" or the import format
  std::vector<double> delta_c;         ///< [m], file order; negative before the contact point
  std::vector<double> force;           ///< [N]
  std::optional<double> noise;         ///< [N], rms of the baseline fit (instrument files)
  std::optional<double> spring_constant;       ///< [N/m] as the import used it
  std::optional<double> contact_uncertainty;   ///< [m], 1 sigma of the contact point
  std::vector<std::string> notes;      ///< what the reader assumed
  nlohmann::json contact = nullptr;    ///< the contact point's record (as import.json's "contact")
};

/// The contact search `import --case` uses for this case and method name: "auto" is
/// zero-force for an attractive-repulsive cantilever with w0 > 0, else the piecewise fit.
/// Throws std::invalid_argument for an unknown method name.
ContactOptions contact_options_for(const model::Case& c, const std::string& method,
                                   std::optional<double> contact_height);

/// Reads DATA. Throws io::ImportError (a std::invalid_argument) naming the file, line and
/// column for a bad cell, fewer than 5 rows, a column of the wrong dimension, rows not in
/// order of Delta_C after the contact point; instrument files fail as `afmshell import` does.
DeformationData read_deformation_data(const std::filesystem::path& path, const model::Case& c,
                                      const DeformationOptions& options = {});

} // namespace afm::analysis
