#include "request_policy.h"

#include <algorithm>
#include <cctype>
#include <random>

#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"

namespace fieldray::viewer {
namespace {

using nlohmann::json;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool isLoopback(const std::string& bind) {
  return bind == "127.0.0.1" || bind == "::1" || bind == "localhost" || bind.rfind("127.", 0) == 0;
}

/// Compares without an early exit, so the time taken does not tell how much of a guess matched.
bool sameSecret(const std::string& a, const char* b) {
  if (!b) return false;
  const std::string given(b);
  if (given.size() != a.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ given[i]);
  return diff == 0;
}

}  // namespace

RequestPolicy::RequestPolicy(const std::string& bind, int port, std::string token)
    : token_(std::move(token)) {
  const std::string p = ":" + std::to_string(port);
  const std::string bracketed = bind.find(':') != std::string::npos ? "[" + bind + "]" : bind;
  printedHost_ = bracketed + p;
  // A loopback server answers to the loopback names only; a server bound elsewhere (an
  // explicit choice to expose the page) also to its own address.
  hosts_ = {"127.0.0.1" + p, "localhost" + p, "[::1]" + p};
  if (!isLoopback(bind)) hosts_.push_back(lower(printedHost_));
  // A wildcard address (0.0.0.0, ::) is reached by names no list can hold (the machine's
  // addresses and host names): any Host with our port is served, the token then being what
  // keeps a rebinding page out, and an Origin must still name the Host it was sent to.
  anyHost_ = bind == "0.0.0.0" || bind == "::";
  port_ = p;
}

bool RequestPolicy::hostAllowed(const std::string& host) const {
  const std::string h = lower(host);
  if (anyHost_)
    return h.size() > port_.size() && h.compare(h.size() - port_.size(), port_.size(), port_) == 0;
  return std::find(hosts_.begin(), hosts_.end(), h) != hosts_.end();
}

std::string RequestPolicy::pageUrl() const {
  return "http://" + printedHost_ + "/?token=" + token_;
}

std::optional<Refusal> RequestPolicy::screen(const std::string& method, const std::string& path,
                                             const char* host, const char* origin,
                                             const char* token, const char* transferEncoding,
                                             long long contentLength) const {
  // DNS rebinding: a page of attacker.example that resolves to 127.0.0.1 sends its own Host.
  if (!host || !hostAllowed(host))
    return Refusal{403, "this server answers only to its loopback address (Host header)"};
  // A cross-origin request (from any page the user has open) names the page's origin.
  if (origin) {
    const std::string o = lower(origin);
    if (o.rfind("http://", 0) != 0 || !hostAllowed(o.substr(7)) ||
        (anyHost_ && o.substr(7) != lower(host)))
      return Refusal{403, "cross-origin requests are refused (Origin header)"};
  }
  const bool api = path.rfind("/api/", 0) == 0;
  if (api && !sameSecret(token_, token))
    return Refusal{403, "missing or wrong session token (open the address the server printed)"};
  const bool post = method == "POST";
  if (!post && method != "GET" && method != "HEAD") return Refusal{405, "method not allowed"};
  if (post != (path == "/api/render" || path == "/api/export"))
    return Refusal{405, "method not allowed for " + path};
  // Bodies are read into memory up to kMaxRequestBody. A chunked (or otherwise framed) body
  // gives no size up front; the server counts its bytes as they arrive and drops the
  // connection past the limit, so the declared size is only the early answer.
  if (contentLength > static_cast<long long>(kMaxRequestBody))
    return Refusal{413, "request body over " + std::to_string(kMaxRequestBody) + " bytes"};
  if (!post && (contentLength > 0 || transferEncoding))
    return Refusal{400, "a " + method + " request has no body"};
  return std::nullopt;
}

std::string makeSessionToken() {
  std::random_device entropy;  // getrandom(2) on Linux
  static const char* const digits = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 4; ++i) {
    const std::uint32_t word = entropy();
    for (int nibble = 0; nibble < 8; ++nibble) token += digits[(word >> (4 * nibble)) & 15];
  }
  return token;
}

json requestPatch(const std::string& body) {
  if (body.empty()) return json::object();
  checkJsonNesting(body, "request");
  json parsed;
  try {
    parsed = json::parse(body);
  } catch (const json::exception& e) {
    throw InputError("request", "", std::string("invalid JSON: ") + e.what());
  }
  if (!parsed.is_object()) throw InputError("request", "", "the body is a JSON object");
  for (const auto& [key, unused] : parsed.items())
    if (key != "patch") throw InputError("request", key, "unknown key (the body holds \"patch\")");
  json patch = parsed.value("patch", json::object());
  if (!patch.is_object()) throw InputError("request", "patch", "the patch is a JSON object");
  return patch;
}

std::string loggable(const std::string& text, std::size_t maxBytes) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < maxBytes; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += char(c);
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (text.size() > maxBytes) out += "...";
  return out;
}

std::string errorJson(const std::string& message) {
  return json{{"error", message}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace fieldray::viewer
