#include "app/run_folder.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace afm::app {
namespace fs = std::filesystem;
namespace {

const std::string kMetadata = "metadata.json";

std::string staging_prefix(const fs::path& dir) { return "." + dir.filename().string() + ".partial-"; }

/// Staging folders of `dir` whose process is gone (a killed run).
void remove_stale(const fs::path& dir) {
  std::error_code ec;
  const std::string prefix = staging_prefix(dir);
  for (const auto& e : fs::directory_iterator(dir.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) == 0 || errno != ESRCH) continue;
    fs::remove_all(e.path(), ec);
  }
}

} // namespace

RunFolder::RunFolder(std::string dir, std::vector<std::string> owned) : owned_(std::move(owned)) {
  fs::path d = fs::absolute(fs::path(dir)).lexically_normal();
  if (d.filename().empty()) d = d.parent_path(); // "out/x/"
  dir_ = d.string();
  std::error_code ec;
  fs::create_directories(d.parent_path(), ec);
  if (ec) throw std::invalid_argument("--out " + dir + ": cannot create " + d.parent_path().string() + ": " + ec.message());
  if (fs::exists(d) && !fs::is_directory(d))
    throw std::invalid_argument("--out " + dir + ": exists and is not a folder");
  remove_stale(d);
  staging_ = (d.parent_path() / (staging_prefix(d) + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw std::invalid_argument("--out " + dir + ": cannot create " + staging_ + ": " + ec.message());
}

RunFolder::~RunFolder() {
  if (!committed_) abandon();
}

void RunFolder::abandon() noexcept {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void RunFolder::commit() {
  if (!fs::exists(dir_)) {
    fs::rename(staging_, dir_);
    committed_ = true;
    return;
  }
  fs::remove(fs::path(dir_) / kMetadata);
  for (const std::string& name : owned_) fs::remove_all(fs::path(dir_) / name);
  for (const auto& e : fs::directory_iterator(staging_))
    if (e.path().filename() != kMetadata) fs::rename(e.path(), fs::path(dir_) / e.path().filename());
  if (fs::exists(fs::path(staging_) / kMetadata)) fs::rename(fs::path(staging_) / kMetadata, fs::path(dir_) / kMetadata);
  fs::remove(staging_);
  committed_ = true;
}

} // namespace afm::app
