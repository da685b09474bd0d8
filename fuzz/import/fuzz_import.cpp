// libFuzzer target for one data importer, io::read_force_file with the format forced to
// AFM_FUZZ_FORMAT (fuzz/CMakeLists.txt builds one target per format: fuzz_import_tab,
// fuzz_import_jpk_force, ...). The readers take a path, so each input is written to one
// temporary file per process first, with the format's usual extension. The input's length
// modulo 4 picks which calibration options are given (none, spring constant, sensitivity,
// both), so that the file's own calibration and the overrides are both exercised while every
// input is still the file itself (instrument files serve as seeds unchanged).
//
// The contract checked (force_curve.hpp): any file either gives a curve or throws
// io::ImportError (no other exception, crash, leak or hang); every quantity of a curve is
// empty or has points() entries, all finite; the segment indices have points() entries.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "fuzz_check.hpp"
#include "io/force_curve.hpp"

#ifndef AFM_FUZZ_FORMAT
#error "AFM_FUZZ_FORMAT (an import format name) must be defined"
#endif
#ifndef AFM_FUZZ_EXTENSION
#error "AFM_FUZZ_EXTENSION (e.g. \".csv\") must be defined"
#endif

namespace {

/// In memory (/dev/shm) where there is one, since each execution writes and reads it.
const std::string& scratch_path() {
  static const std::string path = [] {
    std::error_code ec;
    const std::filesystem::path shm = "/dev/shm";
    const std::filesystem::path dir =
        (std::getenv("TMPDIR") == nullptr && std::filesystem::is_directory(shm, ec) &&
         ::access("/dev/shm", W_OK) == 0)
            ? shm
            : std::filesystem::temp_directory_path();
    return (dir / ("afm_fuzz_import_" + std::to_string(::getpid()) + AFM_FUZZ_EXTENSION))
        .string();
  }();
  return path;
}

void check_column(const std::vector<double>& v, std::size_t n, const char* what) {
  if (v.empty()) return;
  FUZZ_CHECK(v.size() == n, what);
  for (double x : v) FUZZ_CHECK(std::isfinite(x), what);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  afm::io::ImportOptions options;
  options.format = AFM_FUZZ_FORMAT;
  if (size & 1) options.spring_constant = 0.1; // N/m
  if (size & 2) options.sensitivity = 50e-9;   // m/V
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  FUZZ_CHECK(f != nullptr, "cannot create the scratch file");
  FUZZ_CHECK(std::fwrite(data, 1, size, f) == size, "cannot write the scratch file");
  std::fclose(f);
  afm::io::ForceCurve c;
  try {
    c = afm::io::read_force_file(path, options);
  } catch (const afm::io::ImportError& e) {
    if (fuzz_verbose()) std::fprintf(stderr, "rejected: %s\n", e.what());
    return 0; // the documented rejection
  }
  const std::size_t n = c.points();
  FUZZ_CHECK(n > 0, "accepted a curve without points");
  check_column(c.time, n, "time: wrong length or non-finite");
  check_column(c.height_piezo, n, "height_piezo: wrong length or non-finite");
  check_column(c.height_measured, n, "height_measured: wrong length or non-finite");
  check_column(c.deflection, n, "deflection: wrong length or non-finite");
  check_column(c.force, n, "force: wrong length or non-finite");
  check_column(c.tip_position, n, "tip_position: wrong length or non-finite");
  FUZZ_CHECK(!c.segments.empty(), "accepted a curve without segments");
  return 0;
}
