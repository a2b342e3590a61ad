#include "viewer_server.h"

#include <arpa/inet.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <map>
#include <thread>

#include "fieldray/util/error.h"
#include "request_policy.h"
#include "viewer_assets.h"

extern char** environ;

namespace fieldray::viewer {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// How long a client may take to send a whole request (headers and body), and to take a
/// whole response: a slow client (a trickle of header bytes) is cut off then, whatever its
/// pace, so it holds its own connection thread only that long and never blocks the others.
constexpr auto kRequestDeadline = std::chrono::seconds(10);
constexpr auto kResponseDeadline = std::chrono::seconds(60);
/// Connections served at once (one thread each); more are refused at accept. A page uses a
/// handful (a browser opens at most six to a host); 32 leaves room for tabs and slow clients.
constexpr unsigned kMaxConnections = 32;

/// What a request is answered with.
struct Reply {
  int status = 200;
  std::string contentType = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

Reply errorReply(int status, const std::string& message) {
  return Reply{status, "application/json", errorJson(message), {}};
}

/// Per request (MHD's con_cls): the body read so far.
struct PendingRequest {
  std::string body;
  bool answered = false;  ///< refused before its body: the rest is dropped
};

/// The connections open now, with the time each must have finished its request by.
/// MHD has no total deadline (its timeout restarts with every byte), so a watchdog thread
/// shuts the socket of a connection past its deadline; MHD's own thread then sees the end of
/// the stream and closes it. An entry leaves the table (under the lock) before MHD closes
/// its socket, so a shut-down never reaches a reused descriptor.
class ConnectionDeadlines {
 public:
  ConnectionDeadlines() : thread_([this] { watch(); }) {}
  ~ConnectionDeadlines() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void opened(MHD_Connection* c, int fd) {
    std::lock_guard<std::mutex> lock(mutex_);
    open_[c] = {fd, Clock::now() + kRequestDeadline, false};
  }
  void closed(MHD_Connection* c) {
    std::lock_guard<std::mutex> lock(mutex_);
    open_.erase(c);
  }
  /// The request is whole and being answered: no deadline while the handler runs (a render
  /// has its own bound and stops when the client leaves).
  void answering(MHD_Connection* c) { set(c, true, kResponseDeadline); }
  void answered(MHD_Connection* c) { set(c, false, kResponseDeadline); }
  /// A response was sent: the next request on this connection gets a fresh deadline.
  void completed(MHD_Connection* c) { set(c, false, kRequestDeadline); }

 private:
  struct Entry {
    int fd;
    Clock::time_point deadline;
    bool busy;
  };
  void set(MHD_Connection* c, bool busy, Clock::duration from) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = open_.find(c);
    if (it == open_.end()) return;
    it->second.busy = busy;
    it->second.deadline = Clock::now() + from;
  }
  void watch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!done_) {
      wake_.wait_for(lock, std::chrono::milliseconds(250));
      const auto now = Clock::now();
      for (auto& [connection, entry] : open_)
        if (!entry.busy && now > entry.deadline && entry.fd >= 0) {
          ::shutdown(entry.fd, SHUT_RDWR);
          entry.fd = -1;  // once
        }
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::map<MHD_Connection*, Entry> open_;
  std::thread thread_;
};

/// True once the client of `fd` has closed its side (or the socket failed): a render for it
/// is wasted work. Polled once per tile.
bool clientGone(int fd) {
  if (fd < 0) return false;
  pollfd p{fd, POLLRDHUP, 0};
  return ::poll(&p, 1, 0) > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL));
}

int connectionFd(MHD_Connection* c) {
  const MHD_ConnectionInfo* info = MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
  return info ? info->connect_fd : -1;
}

const char* header(MHD_Connection* c, const char* name) {
  return MHD_lookup_connection_value(c, MHD_HEADER_KIND, name);
}

/// The routes (docs/design.md §11) over one session; shared by every connection thread.
class Routes {
 public:
  Routes(const ViewSession& session, const std::atomic<bool>& stop)
      : session_(session), stop_(stop) {
    int count = 0;
    const Asset* files = assets(&count);
    assets_.assign(files, files + count);
  }

  Reply answer(MHD_Connection* c, const std::string& method, const std::string& path,
               const std::string& body) {
    const int fd = connectionFd(c);
    try {
      if (path == "/api/info") return json_(session_.info());
      if (path == "/api/render") return render(fd, body);
      if (path == "/api/export") {
        const char* format = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "format");
        return exportView(fd, format ? format : "", body);
      }
      for (const Asset& asset : assets_)
        if (asset.path == path)
          return Reply{200, std::string(asset.contentType), std::string(asset.bytes), {}};
      return errorReply(404, "not found");
    } catch (const InputError& e) {
      return errorReply(400, e.what());
    } catch (const json::exception& e) {
      return errorReply(400, std::string("invalid request: ") + e.what());
    } catch (const RenderCancelled&) {
      return errorReply(stop_ ? 503 : 409,
                        stop_ ? "the server is stopping" : "superseded by a newer request");
    } catch (const std::bad_alloc&) {
      return errorReply(503, "out of memory");
    } catch (const std::exception& e) {
      // The page learns nothing of the server's internals; its console does.
      std::fprintf(stderr, "fieldray: internal error: %s %s: %s\n", loggable(method, 16).c_str(),
                   loggable(path).c_str(), loggable(e.what(), 400).c_str());
      return errorReply(500, "internal error");
    }
  }

 private:
  static Reply json_(const json& value) {
    return Reply{
        200, "application/json", value.dump(-1, ' ', false, json::error_handler_t::replace), {}};
  }

  Reply render(int fd, const std::string& body) {
    const json patch = requestPatch(body);
    // A newer render request makes the older ones stale: they stop at their next tile.
    const unsigned long long mine = ++generation_;
    const auto start = Clock::now();
    const ViewFrame frame =
        session_.render(patch, [&] { return generation_ != mine || stop_ || clientGone(fd); });
    Reply reply{200, "application/octet-stream", frame.encode(), {}};
    // The server's share of the round trip, for the page's latency figures.
    const std::chrono::duration<double, std::milli> ms = Clock::now() - start;
    reply.headers.emplace_back("X-Render-Ms", std::to_string(ms.count()));
    return reply;
  }

  Reply exportView(int fd, const std::string& format, const std::string& body) {
    const json patch = requestPatch(body);
    Reply reply;
    if (format == "json") {
      reply = json_(session_.exportScene(patch));
      reply.body += "\n";
    } else {
      // One image export at a time: each may be a 4096² render (and its encoded file) within
      // the work bound, and six at once of a small field took 2 GB. The next waits for 429's
      // Retry-After; a render (the page's own view) never waits for an export.
      if (exporting_.exchange(true)) {
        Reply busy = errorReply(429, "an export is running: one at a time, try again when it ends");
        busy.headers.emplace_back("Retry-After", "1");
        return busy;
      }
      struct Release {
        std::atomic<bool>& flag;
        ~Release() { flag = false; }
      } release{exporting_};
      reply.body = session_.exportImage(patch, format, [&] { return stop_ || clientGone(fd); });
      reply.contentType = format == "png" ? "image/png" : "image/x-exr";
    }
    reply.headers.emplace_back("Content-Disposition",
                               "attachment; filename=\"fieldray-view." + format + "\"");
    return reply;
  }

  const ViewSession& session_;
  const std::atomic<bool>& stop_;
  std::vector<Asset> assets_;
  std::atomic<unsigned long long> generation_{0};
  std::atomic<bool> exporting_{false};  ///< an image export is in flight
};

/// Everything MHD's callbacks reach through their closure pointer.
struct ServerContext {
  const RequestPolicy policy;
  Routes& routes;
  ConnectionDeadlines& deadlines;
  bool quiet;
  /// Refusals (4xx) are logged once, the first, so a page cannot flood the terminal.
  mutable std::atomic<bool> refusalLogged{false};
};

MHD_Result queueReply(MHD_Connection* c, const Reply& reply, const ServerContext& server,
                      const char* method, const char* url) {
  MHD_Response* response = MHD_create_response_from_buffer(
      reply.body.size(), const_cast<char*>(reply.body.data()), MHD_RESPMEM_MUST_COPY);
  if (!response) return MHD_NO;
  MHD_add_response_header(response, "Content-Type", reply.contentType.c_str());
  MHD_add_response_header(response, "Cache-Control", "no-store");
  MHD_add_response_header(response, "X-Content-Type-Options", "nosniff");
  MHD_add_response_header(response, "X-Frame-Options", "DENY");
  // The page's address carries the token: never send it on as a referrer.
  MHD_add_response_header(response, "Referrer-Policy", "no-referrer");
  for (const auto& [name, value] : reply.headers)
    MHD_add_response_header(response, name.c_str(), value.c_str());
  if (reply.status >= 400) MHD_add_response_header(response, "Connection", "close");
  const MHD_Result queued = MHD_queue_response(c, unsigned(reply.status), response);
  MHD_destroy_response(response);
  // What a request controls is escaped before it reaches the terminal. A superseded render
  // (409) is the page's normal course while dragging: not logged.
  const bool refusal = reply.status >= 400 && reply.status < 500 && reply.status != 409;
  if (!server.quiet && (reply.status >= 500 || (refusal && !server.refusalLogged.exchange(true))))
    std::fprintf(stderr, "fieldray: %s %s -> %d%s\n", loggable(method, 16).c_str(),
                 loggable(url).c_str(), reply.status,
                 refusal ? " (further refusals are not logged)" : "");
  return queued;
}

MHD_Result onRequest(void* cls, MHD_Connection* c, const char* url, const char* method, const char*,
                     const char* upload, size_t* uploadSize, void** state) {
  auto& server = *static_cast<ServerContext*>(cls);
  if (!*state) {  // the headers are in; nothing of the body has been read
    auto* pending = new PendingRequest;
    *state = pending;
    const char* length = header(c, "Content-Length");
    long long declared = -1;
    if (length) {
      char* end = nullptr;
      declared = std::strtoll(length, &end, 10);
      if (end == length || *end != '\0' || declared < 0) declared = kMaxRequestBody + 1;
    }
    if (const std::optional<Refusal> refusal = server.policy.screen(
            method, url, header(c, "Host"), header(c, "Origin"), header(c, "X-Fieldray-Token"),
            header(c, "Transfer-Encoding"), declared)) {
      pending->answered = true;
      return queueReply(c, errorReply(refusal->status, refusal->message), server, method, url);
    }
    return MHD_YES;
  }
  auto& pending = *static_cast<PendingRequest*>(*state);
  if (*uploadSize != 0) {
    if (pending.answered || pending.body.size() + *uploadSize > kMaxRequestBody)
      return MHD_NO;  // past the limit however the body is framed: drop the connection
    pending.body.append(upload, *uploadSize);
    *uploadSize = 0;
    return MHD_YES;
  }
  if (pending.answered) return MHD_YES;
  server.deadlines.answering(c);
  const Reply reply = server.routes.answer(c, method, url, pending.body);
  server.deadlines.answered(c);
  return queueReply(c, reply, server, method, url);
}

void onCompleted(void* cls, MHD_Connection* c, void** state, MHD_RequestTerminationCode) {
  delete static_cast<PendingRequest*>(*state);
  *state = nullptr;
  static_cast<ServerContext*>(cls)->deadlines.completed(c);
}

void onConnection(void* cls, MHD_Connection* c, void**, MHD_ConnectionNotificationCode code) {
  auto& deadlines = static_cast<ServerContext*>(cls)->deadlines;
  if (code == MHD_CONNECTION_NOTIFY_STARTED)
    deadlines.opened(c, connectionFd(c));
  else
    deadlines.closed(c);
}

/// A listening socket on `bind`:`port` (0: any free port), closed unless handed to MHD.
class ListenSocket {
 public:
  ListenSocket(const std::string& bind, int port, const std::string& file) {
    sockaddr_storage storage{};
    socklen_t size = 0;
    const std::string name = bind == "localhost" ? "127.0.0.1" : bind;
    auto* v4 = reinterpret_cast<sockaddr_in*>(&storage);
    auto* v6 = reinterpret_cast<sockaddr_in6*>(&storage);
    if (inet_pton(AF_INET, name.c_str(), &v4->sin_addr) == 1) {
      v4->sin_family = AF_INET;
      v4->sin_port = htons(uint16_t(port));
      size = sizeof(sockaddr_in);
    } else if (inet_pton(AF_INET6, name.c_str(), &v6->sin6_addr) == 1) {
      v6->sin6_family = AF_INET6;
      v6->sin6_port = htons(uint16_t(port));
      size = sizeof(sockaddr_in6);
      ipv6_ = true;
    } else {
      throw InputError(file, "", "--bind \"" + bind + "\" is not a numeric IP address");
    }
    fd_ = ::socket(storage.ss_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int on = 1;
    if (fd_ >= 0) ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&storage), size) != 0 ||
        ::listen(fd_, 64) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&storage), &size) != 0) {
      if (fd_ >= 0) ::close(fd_);
      throw InputError(file, "",
                       "cannot listen on " + bind + ":" + std::to_string(port) + ": " +
                           std::strerror(errno) + " (in use? --port 0 picks a free one)");
    }
    port_ = ntohs(ipv6_ ? v6->sin6_port : v4->sin_port);
  }
  ~ListenSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  ListenSocket(const ListenSocket&) = delete;
  ListenSocket& operator=(const ListenSocket&) = delete;
  int port() const { return port_; }
  bool ipv6() const { return ipv6_; }
  int fd() const { return fd_; }
  void handedOver() { fd_ = -1; }  // MHD closes it when it stops

 private:
  int fd_ = -1;
  int port_ = 0;
  bool ipv6_ = false;
};

/// The daemon, stopped (its threads joined) when this goes out of scope.
struct Daemon {
  MHD_Daemon* handle = nullptr;
  ~Daemon() {
    if (handle) MHD_stop_daemon(handle);
  }
};

void openBrowser(const std::string& url) {
  const char* argv[] = {"xdg-open", url.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
    std::fprintf(stderr, "fieldray: warning: cannot start xdg-open; open %s yourself\n",
                 url.c_str());
}

}  // namespace

int serve(const ViewSession& session, const ServerOptions& options, StopSignals& signals) {
  std::atomic<bool> stopping{false};
  std::mutex mutex;
  std::condition_variable stopped;
  ConnectionDeadlines deadlines;
  Routes routes(session, stopping);
  // Bound first: the Host check needs the port actually bound, before any request arrives.
  ListenSocket listening(options.bind, options.port, session.file());
  ServerContext context{RequestPolicy(options.bind, listening.port(), makeSessionToken()), routes,
                        deadlines, options.quiet};
  Daemon daemon;
  daemon.handle = MHD_start_daemon(
      MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_THREAD_PER_CONNECTION | MHD_USE_POLL |
          (listening.ipv6() ? MHD_USE_IPv6 : 0),
      0, nullptr, nullptr, &onRequest, &context,     //
      MHD_OPTION_LISTEN_SOCKET, listening.fd(),      //
      MHD_OPTION_CONNECTION_LIMIT, kMaxConnections,  //
      MHD_OPTION_CONNECTION_TIMEOUT, unsigned(std::chrono::seconds(kRequestDeadline).count()),
      MHD_OPTION_CONNECTION_MEMORY_LIMIT, size_t(64 * 1024),  // headers, per connection
      MHD_OPTION_NOTIFY_COMPLETED, &onCompleted, &context,    //
      MHD_OPTION_NOTIFY_CONNECTION, &onConnection, &context,  //
      MHD_OPTION_END);
  if (!daemon.handle)
    throw InputError(session.file(), "", "cannot start the HTTP server on " + options.bind);
  listening.handedOver();

  signals.onStop([&] {
    stopping = true;  // renders in flight stop at their next tile
    std::lock_guard<std::mutex> lock(mutex);
    stopped.notify_all();
  });
  const std::string url = context.policy.pageUrl();
  std::fprintf(stderr, "fieldray: viewing %s at %s (Ctrl-C stops)\n", session.file().c_str(),
               url.c_str());
  std::fflush(stderr);
  if (options.open) openBrowser(url);
  {
    std::unique_lock<std::mutex> lock(mutex);
    stopped.wait(lock, [&] { return stopping.load(); });
  }
  MHD_stop_daemon(daemon.handle);  // joins the connection threads
  daemon.handle = nullptr;
  signals.onStop({});
  if (!options.quiet) std::fprintf(stderr, "fieldray: viewer stopped\n");
  return 0;
}

}  // namespace fieldray::viewer
