#include "app/watchdog.hpp"

#include <unistd.h>

namespace afm::app {

using Clock = std::chrono::steady_clock;

Watchdog::Watchdog(double limit_seconds, std::function<void()> on_fire)
    : limit_(limit_seconds), on_fire_(std::move(on_fire)), last_(Clock::now().time_since_epoch().count()) {
  if (limit_seconds > 0) thread_ = std::thread([this] { watch(); });
}

Watchdog::~Watchdog() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Watchdog::beat() { last_ = Clock::now().time_since_epoch().count(); }

void Watchdog::watch() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    const Clock::time_point last{Clock::duration(last_.load())};
    const auto deadline = last + std::chrono::duration_cast<Clock::duration>(limit_);
    if (Clock::now() >= deadline) {
      on_fire_();
      ::_exit(3);
    }
    stop_cv_.wait_until(lock, deadline);
  }
}

} // namespace afm::app
