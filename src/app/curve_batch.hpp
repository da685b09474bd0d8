#pragma once
// DATA as a folder of curves (issue 11 item 6): `afmshell fit DIR/ ...` and `afmshell estimate
// DIR/ ...` run one fit or estimate per data file on a pool of threads and write one table, one
// row per curve, plus the whole records (docs/fitting.md, docs/estimate.md "A folder of curves").
// A curve that cannot be read or fitted is a row with its status and reason, never a stop. Each
// curve is done on its own (nothing passes from one curve to another), and the rows are in the
// order of the file names, so neither the order of the files nor the threads change the table.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>
#include <nlohmann/json.hpp>

#include "analysis/deformation_data.hpp"

namespace afm::app {

struct BatchFile {
  std::string name;           ///< the table's `file`: the name inside DIR, or the path as given
  std::filesystem::path path;
};

/// The curves DATA names when it is a batch: one folder (its regular files; hidden files and
/// subfolders are left out) or several files; sorted by name. nullopt for a single file (not a
/// batch). Throws std::invalid_argument for a missing path, a folder among several DATA, a file
/// given twice, a folder without files.
std::optional<std::vector<BatchFile>> batch_files(const std::vector<std::string>& data);

/// One curve's record: the command's JSON contract (fit_json / estimate_json and the data's
/// record), holding at least "status" and "reason".
using CurveJob = std::function<nlohmann::json(const analysis::DeformationData&)>;
using CurveReader = std::function<analysis::DeformationData(const std::filesystem::path&)>;

struct BatchSpec {
  std::string command;                 ///< "fit" | "estimate"
  std::string table;                   ///< "fits" | "estimates": OUT/<table>.csv and .json
  std::string out;
  std::string case_path;
  std::vector<std::string> data;       ///< DATA as given
  bool format_given = false;           ///< --format: no file is skipped as unidentified
  int threads = 0;                     ///< 0: the hardware concurrency
  bool quiet = false;
  std::vector<std::string> properties; ///< value and stderr columns, in this order
  std::vector<std::string> metrics;    ///< top-level record keys after them (r2, rms_N, ...)
  std::vector<std::string> ok_status;  ///< statuses that count as success ("converged" | "ok")
  nlohmann::json settings = nlohmann::json::object(); ///< the options, for the .json
};

/// The fields a command's options share (out, case_path, data, data_options->format, threads,
/// quiet: FitCli and EstimateCli), for `command` writing OUT/<table>.csv.
template <class Cli> BatchSpec batch_spec(std::string command, std::string table, const Cli& o) {
  BatchSpec spec;
  spec.command = std::move(command);
  spec.table = std::move(table);
  spec.out = o.out;
  spec.case_path = o.case_path;
  spec.data = o.data;
  spec.format_given = !o.data_options->format.empty();
  spec.threads = o.threads;
  spec.quiet = o.quiet;
  return spec;
}

/// Status of a file whose format the reader cannot identify (it is not DATA): it does not count
/// against the exit code. A file that is identified and cannot be read is "unreadable".
inline constexpr const char* kSkipped = "skipped";

/// Reads and runs `job` on every file on spec.threads threads (a failure of one is its row),
/// with a progress line on a terminal; writes OUT/<table>.csv and OUT/<table>.json. Returns 0
/// when every file but the skipped ones has an ok status, 3 otherwise (or when all were skipped).
/// Throws std::invalid_argument for --threads < 0 or an --out that is the DATA folder.
int run_batch(const BatchSpec& spec, const std::vector<BatchFile>& files, const CurveReader& read,
              const CurveJob& job);

/// The table: file, status, reason, then <property> and <property>_stderr for each of
/// `properties` (and any further {value, stderr} object the records hold, by name), then the
/// `metrics`; one row per record ("file" key), numbers %.10g in SI, empty cells for null.
std::vector<std::string> batch_columns(const std::vector<nlohmann::json>& records, const std::vector<std::string>& properties,
                                       const std::vector<std::string>& metrics);
std::string batch_csv(const std::vector<nlohmann::json>& records, const std::vector<std::string>& properties,
                      const std::vector<std::string>& metrics);

} // namespace afm::app
