#include "app/run_plot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

extern char** environ;

namespace afm::app {

PlotOutcome run_plot(const std::string& python, const std::string& script, const std::string& dir) {
  if (script.empty() || !std::filesystem::exists(script)) return {false, "plot script " + script + " not found"};
  if (!std::filesystem::exists(python)) return {false, python + " not found"};
  std::vector<std::string> args{python, script, dir};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int err = posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ); err != 0)
    return {false, "cannot start " + python + ": " + std::strerror(err)};
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return {false, "waiting for " + python + ": " + std::strerror(errno)};
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {true, ""};
  if (WIFEXITED(status)) return {false, python + " " + script + " exited with code " + std::to_string(WEXITSTATUS(status))};
  return {false, python + " " + script + " was killed by signal " + std::to_string(WTERMSIG(status))};
}

} // namespace afm::app
