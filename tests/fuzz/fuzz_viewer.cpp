// The viewer's request handling without sockets (docs/design.md §11): an input is a request as
// its parts, one per line — Host, Origin ("-" for none), token, "METHOD PATH" — then the
// body. It is screened by the server's RequestPolicy; a request that passes has its body
// parsed and rendered by a ViewSession over an analytic scene, its image held to 4×4 so that
// every input is quick; the request's log line is checked to hold printable ASCII only. The
// contract: only a Refusal, an InputError or RenderCancelled, never
// another exception, a crash or a hang.
#include <sstream>

#include "fieldray/viewer/view_session.h"
#include "fuzz_support.h"
#include "viewer/request_policy.h"

namespace {

constexpr const char* kToken = "0123456789abcdef0123456789abcdef";

const fieldray::ViewSession& session() {
  static const auto s = fieldray::ViewSession::openScene(
      nlohmann::json::parse(R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0],
        "charge": 1}, {"position": [0.5, 0, 0], "charge": -0.5}], "box": [[-1, -1, -1], [1, 1, 1]]},
        "image": {"width": 4, "height": 4}})"),
      "fuzz.json");
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string host, origin, token, start;
  std::getline(in, host);
  std::getline(in, origin);
  std::getline(in, token);
  std::getline(in, start);
  const std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string method = start.substr(0, start.find(' '));
  const std::string path =
      start.find(' ') == std::string::npos ? "" : start.substr(start.find(' ') + 1);
  // What the terminal log prints of a request: printable ASCII only, bounded.
  for (const std::string& text : {method, path, body}) {
    const std::string line = fieldray::viewer::loggable(text);
    if (line.size() > 4 * 120 + 3) __builtin_trap();
    for (char c : line)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f)
        __builtin_trap();
  }
  const fieldray::viewer::RequestPolicy policy("127.0.0.1", 8765, kToken);
  if (policy.screen(method, path, host.c_str(), origin == "-" ? nullptr : origin.c_str(),
                    token.c_str(), nullptr, static_cast<long long>(body.size())))
    return 0;
  try {
    nlohmann::json patch = fieldray::viewer::requestPatch(body);
    if (patch.is_object()) patch["image"] = {{"width", 4}, {"height", 4}};
    if (path == "/api/render") session().render(patch).encode();
    if (path == "/api/export") session().exportScene(patch);
  } catch (const fieldray::InputError& e) {
    fieldray::viewer::errorJson(e.what());  // must serialise whatever the message quotes
  } catch (const fieldray::RenderCancelled&) {
  }
  return 0;
}
