#pragma once
// Running the afmshell binary from a test (tests only): a scratch directory per test process,
// the command's output, its exit code.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace afm::testcases {

/// <tmp>/afm_<tag>_<pid>, created.
inline std::string scratch_dir(const std::string& tag) {
  auto d = std::filesystem::temp_directory_path() / ("afm_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

inline std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// `afmshell ARGS` with stdout and stderr into `out` (via a log in `dir`); its exit code, -1
/// when it did not exit normally.
inline int run_afmshell(const std::string& args, const std::string& dir, std::string& out) {
  const std::string log = dir + "/log.txt";
  const int rc = std::system((std::string(AFM_BINARY) + " " + args + " > " + log + " 2>&1").c_str());
  out = slurp(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

} // namespace afm::testcases
