// The HTTP side of `fieldray view` (docs/design.md §11): libmicrohttpd on a loopback address,
// serving the page's own assets (compiled in) and the JSON/binary endpoints over a ViewSession.
// It is built into the HTTP module (server_module.h), so only that shared object links
// libmicrohttpd.
#pragma once

#include <string>

#include "fieldray/viewer/view_session.h"
#include "stop_signals.h"

namespace fieldray::viewer {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8765;     ///< 0: any free port
  bool open = false;   ///< start the desktop's browser (xdg-open) on the page
  bool quiet = false;  ///< no request log
};

/// Serves `session` until a stop signal; returns the exit status (0 on a clean stop).
int serve(const ViewSession& session, const ServerOptions& options, StopSignals& signals);

}  // namespace fieldray::viewer
