// The HTTP side of `fieldray view` (docs/design.md §11): cpp-httplib on a loopback address,
// serving the page's own assets (compiled into the binary) and four JSON/binary endpoints over
// a ViewSession. Only this file and its .cpp see httplib.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "fieldray/viewer/view_session.h"

namespace fieldray::viewer {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8765;     ///< 0: any free port
  bool open = false;   ///< start the desktop's browser (xdg-open) on the page
  bool quiet = false;  ///< no request log
};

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

/// Serves `session` until a stop signal; returns the exit status (0 on a clean stop).
int serve(const ViewSession& session, const ServerOptions& options, StopSignals& signals);

}  // namespace fieldray::viewer
