// libFuzzer target: the reader of `afmshell crosscheck --against CURVE.csv`,
// analysis::read_force_csv. It reads a path, so each input is written to one temporary file
// per process first.
//
// The contract checked (curve_compare.hpp): any file either gives a curve or throws
// std::runtime_error; a curve has as many forces as deformations, at least one point, only
// finite numbers, and deformations in ascending order.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "analysis/curve_compare.hpp"
#include "fuzz_check.hpp"

namespace {

/// In memory (/dev/shm) where there is one, since each execution writes and reads it.
const std::string& scratch_path() {
  static const std::string path = [] {
    std::error_code ec;
    const std::filesystem::path shm = "/dev/shm";
    const std::filesystem::path dir = (std::getenv("TMPDIR") == nullptr &&
                                       std::filesystem::is_directory(shm, ec) && ::access("/dev/shm", W_OK) == 0)
                                          ? shm
                                          : std::filesystem::temp_directory_path();
    return (dir / ("afm_fuzz_force_csv_" + std::to_string(::getpid()) + ".csv")).string();
  }();
  return path;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  FUZZ_CHECK(f != nullptr, "cannot create the scratch file");
  FUZZ_CHECK(std::fwrite(data, 1, size, f) == size, "cannot write the scratch file");
  std::fclose(f);
  afm::analysis::SampledCurve curve;
  try {
    curve = afm::analysis::read_force_csv(path);
  } catch (const std::runtime_error& e) {
    if (fuzz_verbose()) std::fprintf(stderr, "rejected: %s\n", e.what());
    return 0; // the documented rejection
  }
  FUZZ_CHECK(!curve.delta_c.empty(), "accepted a curve without points");
  FUZZ_CHECK(curve.delta_c.size() == curve.force.size(), "deformations and forces differ in number");
  for (std::size_t i = 0; i < curve.delta_c.size(); ++i) {
    FUZZ_CHECK(std::isfinite(curve.delta_c[i]) && std::isfinite(curve.force[i]),
               "accepted a non-finite value");
    if (i > 0) FUZZ_CHECK(curve.delta_c[i - 1] <= curve.delta_c[i], "deformations not sorted");
  }
  return 0;
}
