#pragma once
// The output folder of one run, never half-written: the run is written into a hidden sibling
// (<parent>/.<name>.partial-<pid>) and moved into place when complete, metadata.json last, so a
// folder with metadata.json holds one whole run. What the run owns in the folder (curve.csv,
// metadata.json, shapes/, ...) is cleared first; anything else in it is left alone.
#include <string>
#include <vector>

namespace afm::app {

class RunFolder {
 public:
  /// Creates the staging folder next to `dir` (and `dir`'s parents) and removes staging folders
  /// left by killed runs. Throws std::invalid_argument when `dir` cannot be written.
  RunFolder(std::string dir, std::vector<std::string> owned);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::string& dir() const { return dir_; }
  const std::string& staging() const { return staging_; }
  /// `name` inside the staging folder, where the run writes it.
  std::string path(const std::string& name) const { return staging_ + "/" + name; }

  /// Moves the run into `dir`: removes the entries it owns from `dir` (metadata.json first),
  /// then moves every staged entry in, metadata.json last.
  void commit();
  /// Removes the staging folder (safe to call from a watchdog before the process ends).
  void abandon() noexcept;

 private:
  std::string dir_, staging_;
  std::vector<std::string> owned_;
  bool committed_ = false;
};

} // namespace afm::app
