// Ctrl-C and SIGTERM for `fieldray view` (docs/design.md §11): a load in progress ends at once,
// a serving viewer stops cleanly.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

namespace fieldray::viewer {

/// SIGINT and SIGTERM, taken by one thread of their own from construction on (make it before
/// any other thread starts, so every thread inherits the blocked mask): before onStop() they
/// end the process at once (a load in progress), after it they call the stop function.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  void onStop(std::function<void()> stop);

 private:
  std::atomic<bool> done_{false};
  std::mutex mutex_;
  std::function<void()> stop_;
  std::thread thread_;
};

}  // namespace fieldray::viewer
