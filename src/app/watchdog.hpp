#pragma once
// A bound on the time one equilibrium solve may take: when no heartbeat (one per solve or curve
// point) arrives for `limit` seconds, `on_fire` runs (it says why, on stderr, and cleans up) and
// the process ends with exit code 3, the code of a curve that stopped early.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace afm::app {

class Watchdog {
 public:
  /// No thread when limit_seconds <= 0.
  Watchdog(double limit_seconds, std::function<void()> on_fire);
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  void beat();

 private:
  void watch();
  std::chrono::duration<double> limit_;
  std::function<void()> on_fire_;
  std::atomic<std::chrono::steady_clock::rep> last_;
  std::mutex mutex_;
  std::condition_variable stop_cv_;
  bool stop_ = false;
  std::thread thread_;
};

} // namespace afm::app
