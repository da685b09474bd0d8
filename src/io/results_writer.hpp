#pragma once
// Writes a traced force curve in SI units: curve.csv, metadata.json, shapes/*.csv.
// Every file is written to a temporary name and renamed when complete, and no non-finite
// number is ever written as a result.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "model/case.hpp"
#include "model/model.hpp"
#include "path/continuation.hpp"

namespace afm::io {

struct RunInfo {
  std::string solver;            ///< "shooting" or "fem"
  nlohmann::json solver_settings;
  double seconds = 0.0;
};

/// Column names of curve.csv (the public contract of the output).
const std::vector<std::string>& curve_columns();
/// The columns curve.csv adds after curve_columns() when a measurement effect is on
/// (model/measurement_effects.hpp): delta_measured_m, force_measured_N.
const std::vector<std::string>& measured_columns();

/// Converts one curve point to the SI row of curve.csv.
std::vector<double> curve_row(const model::Model& m, const path::CurvePoint& p);

/// A column appended to curve.csv: one value per contact-branch point (ForceCurve::points).
struct ExtraColumn {
  std::string name;
  std::vector<double> values;
};

/// approach.csv: the approach branch before the zero-force point (Delta_C < 0: the film's
/// attraction before contact), curve_columns(), in the order traced (from far to the contact).
void write_approach_csv(const std::string& path, const model::Model& m, const path::ForceCurve& c);

/// curve.csv: curve_columns() and then `extra` in order (e.g. dF_d<KEY> of --derivatives).
void write_curve_csv(const std::string& path, const model::Model& m, const path::ForceCurve& c,
                     const std::vector<ExtraColumn>& extra = {});
/// measured_columns() of the curve's points, measure(me, Delta_C, F) in SI; none when no
/// measurement effect is on (me.any() false).
std::vector<ExtraColumn> measured_extra_columns(const model::Model& m, const path::ForceCurve& c,
                                                const model::MeasurementEffects& me);
void write_profile_csv(const std::string& path, const model::Model& m, const path::Profile& p);
/// metadata.json `snapshots`: per request, the Delta_C asked for and given [m], whether solved
/// there exactly, the file written (files[k], for the written ones) and the failure, if any.
nlohmann::json snapshots_metadata(const model::Model& m, const std::vector<path::Snapshot>& snaps,
                                  const std::vector<std::string>& files);
nlohmann::json metadata(const model::Case& cs, const model::Model& m, const path::ForceCurve& c,
                        const RunInfo& info);
/// Writes `text` to `path` through a temporary sibling renamed into place; on failure removes
/// the temporary and throws std::runtime_error.
void write_text_atomically(const std::string& path, const std::string& text);

/// `text` with every spelled non-finite number ("nan", "-nan", "inf") replaced by "non-finite",
/// for reasons and messages that quote a solver's numbers.
std::string finite_text(const std::string& text);

} // namespace afm::io
