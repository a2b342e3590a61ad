#include "viewer_server.h"

#include <httplib.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"
#include "viewer_assets.h"

extern char** environ;

namespace fieldray::viewer {
namespace {

using nlohmann::json;

/// The largest request body: a view patch is a few kilobytes.
constexpr std::size_t kMaxBody = 1 << 20;

/// The `patch` member of a request body (an empty patch when the body is empty).
json requestPatch(const httplib::Request& request) {
  if (request.body.empty()) return json::object();
  checkJsonNesting(request.body, "request");
  json body;
  try {
    body = json::parse(request.body);
  } catch (const json::exception& e) {
    throw InputError("request", "", std::string("invalid JSON: ") + e.what());
  }
  if (!body.is_object()) throw InputError("request", "", "the body is a JSON object");
  for (const auto& [key, unused] : body.items())
    if (key != "patch") throw InputError("request", key, "unknown key (the body holds \"patch\")");
  return body.value("patch", json::object());
}

void sendError(httplib::Response& response, int status, const std::string& message) {
  response.status = status;
  response.set_content(json{{"error", message}}.dump(), "application/json");
}

/// Runs `handler`; input errors become 400 with the message, as the CLI would print it.
template <typename Handler>
void guarded(httplib::Response& response, Handler&& handler) {
  try {
    handler();
  } catch (const InputError& e) {
    sendError(response, 400, e.what());
  } catch (const json::exception& e) {
    sendError(response, 400, std::string("invalid request: ") + e.what());
  }
}

void openBrowser(const std::string& url) {
  const char* argv[] = {"xdg-open", url.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
    std::fprintf(stderr, "fieldray: warning: cannot start xdg-open; open %s yourself\n",
                 url.c_str());
}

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
    while (!done_) {
      const int signal = sigtimedwait(&set, nullptr, &tick);
      if (signal <= 0) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!stop_) std::_Exit(128 + signal);  // still loading: nothing written, nothing to keep
      stop_();
      return;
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

int serve(const ViewSession& session, const ServerOptions& options, StopSignals& signals) {
  httplib::Server server;
  server.set_payload_max_length(kMaxBody);
  server.set_tcp_nodelay(true);  // no Nagle delay between the header and body writes
  // A newer render request makes the older ones stale: they stop at their next tile.
  std::atomic<unsigned long long> renderGeneration{0};

  int count = 0;
  const Asset* files = assets(&count);
  for (int i = 0; i < count; ++i) {
    const Asset asset = files[i];
    server.Get(std::string(asset.path), [asset](const httplib::Request&, httplib::Response& res) {
      res.set_content(asset.bytes.data(), asset.bytes.size(),
                      std::string(asset.contentType).c_str());
      res.set_header("Cache-Control", "no-store");
    });
  }
  server.Get("/api/info", [&](const httplib::Request&, httplib::Response& res) {
    guarded(res, [&] { res.set_content(session.info().dump(), "application/json"); });
  });
  server.Post("/api/render", [&](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const json patch = requestPatch(req);
      const unsigned long long mine = ++renderGeneration;
      try {
        const auto start = std::chrono::steady_clock::now();
        const ViewFrame frame = session.render(patch, [&] { return renderGeneration != mine; });
        res.set_content(frame.encode(), "application/octet-stream");
        // The server's share of the round trip, for the page's latency figures.
        const std::chrono::duration<double, std::milli> ms =
            std::chrono::steady_clock::now() - start;
        res.set_header("X-Render-Ms", std::to_string(ms.count()));
      } catch (const RenderSuperseded&) {
        sendError(res, 409, "superseded by a newer request");
      }
    });
  });
  server.Post("/api/export", [&](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const std::string format = req.get_param_value("format");
      const json patch = requestPatch(req);
      std::string name = "fieldray-view." + format;
      if (format == "json") {
        res.set_content(session.exportScene(patch).dump(2) + "\n", "application/json");
      } else {
        const std::string bytes = session.exportImage(patch, format);
        res.set_content(bytes, format == "png" ? "image/png" : "image/x-exr");
      }
      res.set_header("Content-Disposition", "attachment; filename=\"" + name + "\"");
    });
  });
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty())
      sendError(res, res.status, res.status == 404 ? "not found" : "bad request");
  });
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res,
                                  std::exception_ptr) { sendError(res, 500, "internal error"); });
  if (!options.quiet)
    server.set_logger([](const httplib::Request& req, const httplib::Response& res) {
      if (res.status >= 400)
        std::fprintf(stderr, "fieldray: %s %s -> %d\n", req.method.c_str(), req.path.c_str(),
                     res.status);
    });

  signals.onStop([&server] { server.stop(); });
  int port = options.port;
  if (port == 0) {
    port = server.bind_to_any_port(options.bind);
  } else if (!server.bind_to_port(options.bind, port)) {
    port = -1;
  }
  if (port < 0)
    throw InputError(session.file(), "",
                     "cannot listen on " + options.bind + ":" + std::to_string(options.port) +
                         " (in use? --port 0 picks a free one)");
  const std::string host =
      options.bind.find(':') != std::string::npos ? "[" + options.bind + "]" : options.bind;
  const std::string url = "http://" + host + ":" + std::to_string(port) + "/";
  std::fprintf(stderr, "fieldray: viewing %s at %s (Ctrl-C stops)\n", session.file().c_str(),
               url.c_str());
  std::fflush(stderr);
  if (options.open) openBrowser(url);
  server.listen_after_bind();
  signals.onStop({});
  if (!options.quiet) std::fprintf(stderr, "fieldray: viewer stopped\n");
  return 0;
}

}  // namespace fieldray::viewer
