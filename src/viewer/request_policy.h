// What the viewer's server accepts, as pure functions over a request's parts (docs/design.md
// §11, "Every request is hostile"): any web page the user opens can send requests to a
// loopback server (a cross-origin text/plain POST needs no preflight) and, by DNS rebinding,
// read its answers. So a request is served only when its Host names this server (loopback or
// the bound address, with our port), its Origin (when sent) is this server's own, and, for
// /api/, it carries the session's random token. Kept apart from the HTTP library so the
// libFuzzer target (tests/fuzz/fuzz_viewer.cpp) drives exactly this code.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace fieldray::viewer {

/// The largest request body: a view patch is a few kilobytes.
constexpr std::size_t kMaxRequestBody = 1 << 20;

/// The refusal of a request (HTTP status and message), or none.
struct Refusal {
  int status = 0;
  std::string message;
};

class RequestPolicy {
 public:
  /// `bind` is the listening address, `port` the bound port, `token` the session's secret.
  RequestPolicy(const std::string& bind, int port, std::string token);

  /// Screens a request by its start line and headers, before any body is read. Null values
  /// are absent headers. `contentLength` is the declared body size (-1: none declared).
  std::optional<Refusal> screen(const std::string& method, const std::string& path,
                                const char* host, const char* origin, const char* token,
                                const char* transferEncoding, long long contentLength) const;

  const std::string& token() const { return token_; }
  /// The page's address as the server prints it (token included).
  std::string pageUrl() const;

 private:
  bool hostAllowed(const std::string& host) const;
  std::vector<std::string> hosts_;  ///< "127.0.0.1:8765", "localhost:8765", ... (lower case)
  std::string printedHost_;
  std::string token_;
  bool anyHost_ = false;  ///< bound to a wildcard address: any Host with our port
  std::string port_;      ///< ":PORT"
};

/// A random token for a session: 128 bits from the system's entropy source, in hex.
std::string makeSessionToken();

/// The `patch` member of a request body (an empty patch for an empty body); InputError on
/// anything else, with the file named "request".
nlohmann::json requestPatch(const std::string& body);

/// Text a request controls (its method, its decoded path, an exception that quotes them) as
/// the terminal may print it: every byte that is not printable ASCII (controls, DEL, every byte
/// of a non-ASCII character, which may be a C1 control) becomes \xHH, and it is cut at
/// `maxBytes` with "…". A page can send any request to a loopback server; none may write
/// escape sequences, a clear-screen or a forged line to the user's terminal.
std::string loggable(const std::string& text, std::size_t maxBytes = 120);

/// `{"error": message}` as JSON text; bytes that are not UTF-8 become U+FFFD, so a message
/// quoting a hostile body can always be sent.
std::string errorJson(const std::string& message);

}  // namespace fieldray::viewer
