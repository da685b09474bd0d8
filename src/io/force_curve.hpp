#pragma once
// A measured AFM force curve as the instruments export it, read into SI arrays
// (docs/data-import.md). One reader per format; read_force_file() picks it.
//
//   tab        afmformats .tab (# BEGIN METADATA / JSON / # END METADATA, # column names)
//   jpk-force  JPK .jpk-force zip (header.properties, segments/N/..., big-endian channels)
//   jpk-txt    JPK "TEXT EXPORT" .txt (# key: value, # segment:, # columns:, # units:)
//   workshop   AFM Workshop CSV (preamble, Extend Z-Sense(nm),Extend Force(nN)|T-B(V),...)
//   ntmdt      NT-MDT Nova .txt (no header, tabs, decimal commas: height, approach, retract)
//   plain      CSV/TSV with units in the header names (force_nN, height (um), time_s, ...)
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace afm::io {

/// A bad input file: the message names the file, the line and column (where there is one),
/// what was found and what is allowed.
class ImportError : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

struct ImportOptions {
  std::optional<double> spring_constant; ///< k [N/m]; overrides the file's
  std::optional<double> sensitivity;     ///< InvOLS [m/V]; overrides the file's
  std::string format;                    ///< one of import_formats(); empty: detected
};

struct SegmentInfo {
  int index = 0;
  std::string name; ///< approach | retract | pause | the file's own name (extend, ...)
  std::size_t points = 0;
};

/// Rows in file order. A quantity the file does not carry is an empty vector; a present one
/// has points() entries, all finite.
struct ForceCurve {
  std::string format;
  std::string source;
  std::optional<double> spring_constant; ///< [N/m] as used for force_N
  std::optional<double> sensitivity;     ///< [m/V] as used for deflection_m
  std::vector<int> segment;              ///< 0 approach/extend, 1 retract, more for pauses
  std::vector<double> time;              ///< [s]
  std::vector<double> height_piezo;      ///< [m], the file's sign convention
  std::vector<double> height_measured;   ///< [m], the file's sign convention
  std::vector<double> deflection;        ///< [m], F/k where the file gives only force
  std::vector<double> force;             ///< [N], k * deflection where it gives only deflection
  std::vector<double> tip_position;      ///< [m], height + F/k where the file has none
  std::vector<SegmentInfo> segments;
  nlohmann::json header = nlohmann::json::object(); ///< every header key read, as read

  std::size_t points() const { return segment.size(); }
  /// The height Delta_C is measured with: piezo if present, else measured (empty if neither).
  const std::vector<double>& travel_height() const {
    return height_piezo.empty() ? height_measured : height_piezo;
  }
};

/// The format names --format accepts.
const std::vector<std::string>& import_formats();

/// Reads `path`. The format is `options.format`, or detected from the extension and the
/// content. Throws ImportError for a file that cannot be read as that format, a missing
/// column, a non-numeric or non-finite cell (file, line, column), too few points, and a
/// spring constant or sensitivity the file needs but does not carry (naming
/// --spring-constant / --sensitivity).
ForceCurve read_force_file(const std::filesystem::path& path, const ImportOptions& options);

} // namespace afm::io
