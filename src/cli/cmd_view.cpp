// `fieldray view`: a scene (or a field file, or a saved property image) served to a browser
// page on a loopback address (docs/design.md §11).
#include "commands.h"
#include "fieldray/io/formats.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/viewer/view_session.h"
#include "render_image.h"
#include "viewer/http_module.h"

namespace fieldray::cli {

int runView(const ViewOptions& options) {
  viewer::StopSignals signals;  // first: the load's threads inherit the blocked signals
  const std::string ext = lowerExtension(options.file);
  const std::unique_ptr<ViewSession> session = ext == ".exr"
                                                   ? ViewSession::openProperties(options.file)
                                                   : ViewSession::open(Session::open(options.file));
  viewer::ServerOptions server;
  server.bind = options.bind;
  server.port = options.port;
  server.open = options.open;
  server.quiet = options.quiet;
  int status = 0;
  throwIfFailed(viewer::httpModule().serve(*session, server, signals, status));
  return status;
}

}  // namespace fieldray::cli
