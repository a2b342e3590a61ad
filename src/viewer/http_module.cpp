// The HTTP module's entry point (http_module.h): serve, with whatever it throws returned as a
// ModuleStatus.
#include "http_module.h"

#include <cstring>

#include "fieldray/build_token.h"

namespace fieldray::viewer {
namespace {

class MicrohttpdModule final : public HttpModule {
 public:
  ModuleStatus serve(const ViewSession& session, const ServerOptions& options, StopSignals& signals,
                     int& exitStatus) const override {
    return guardedCall([&] { exitStatus = viewer::serve(session, options, signals); });
  }
};

}  // namespace
}  // namespace fieldray::viewer

extern "C" __attribute__((visibility("default"))) const fieldray::viewer::HttpModule*
fieldray_http_module(const char* buildToken) {
  static const fieldray::viewer::MicrohttpdModule module;
  return std::strcmp(buildToken, fieldray::kBuildToken) == 0 ? &module : nullptr;
}
