#include "stop_signals.h"

#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <csignal>
#include <cstdlib>

namespace fieldray::viewer {
namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

StopSignals::StopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  // A shell starts background jobs with SIGINT ignored, and an ignored signal is never
  // pending: take the default disposition, then block, so that only this thread receives them.
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread started after this
  thread_ = std::thread([this, set] {
    const timespec tick{0, 200 * 1000 * 1000};
    int first = 0;
    auto firstAt = Clock::now();
    while (!done_) {
      const int signal = sigtimedwait(&set, nullptr, &tick);
      // A stop that has not finished in a few seconds, or a second signal, ends the process.
      if (first && (signal > 0 || Clock::now() - firstAt > std::chrono::seconds(5)))
        std::_Exit(128 + first);
      if (signal <= 0) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!stop_) std::_Exit(128 + signal);  // still loading: nothing written, nothing to keep
      stop_();
      first = signal;
      firstAt = Clock::now();
    }
  });
}

StopSignals::~StopSignals() {
  done_ = true;
  thread_.join();
}

void StopSignals::onStop(std::function<void()> stop) {
  std::lock_guard<std::mutex> lock(mutex_);
  stop_ = std::move(stop);
}

}  // namespace fieldray::viewer
