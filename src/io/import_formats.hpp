#pragma once
// The per-format readers behind read_force_file() and the calibration rules they share.
#include <filesystem>
#include <optional>
#include <string>

#include "io/force_curve.hpp"

namespace afm::io::detail {

ForceCurve read_tab(const std::filesystem::path& path, const ImportOptions& o);
ForceCurve read_jpk_force(const std::filesystem::path& path, const ImportOptions& o);
ForceCurve read_jpk_txt(const std::filesystem::path& path, const ImportOptions& o);
ForceCurve read_workshop(const std::filesystem::path& path, const ImportOptions& o);
ForceCurve read_ntmdt(const std::filesystem::path& path, const ImportOptions& o);
ForceCurve read_plain(const std::filesystem::path& path, const ImportOptions& o);

/// The format of `path` from its extension and first lines; empty when none fits.
std::string detect_format(const std::filesystem::path& path);

/// The option's value, else the file's; throws ImportError naming `what`, the option that
/// supplies it and why it is needed when neither has one.
double require_spring_constant(const std::string& path, const ImportOptions& o,
                               std::optional<double> from_file, const std::string& why);
double require_sensitivity(const std::string& path, const ImportOptions& o,
                           std::optional<double> from_file, const std::string& why);

/// For files whose force and deflection were computed by the instrument with the file's
/// calibration: rescales them to the options' spring constant and sensitivity (deflection
/// by s'/s, force by s'/s * k'/k) and records the calibration used.
void recalibrate(ForceCurve& c, const std::string& path, std::optional<double> file_k,
                 std::optional<double> file_s, const ImportOptions& o);

} // namespace afm::io::detail
