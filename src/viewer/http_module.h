// The HTTP module's interface (docs/design.md §6, "Start-up"): `fieldray view`'s server
// (viewer_server.h) lives in a separate shared object, `libfieldray_http.so`, opened with dlopen
// when a viewer starts serving. libmicrohttpd brings gnutls and its eight libraries, whose
// loading and constructors cost every process ~6 ms before `main` (tests/bench/ab_startup.sh).
//
// What crosses: the ViewSession, the options and the StopSignals, fieldray's own types, so like
// the other modules (util/plugin_module.h) it accepts only the core of its own build, links its
// own hidden copy of the viewer and core code it uses, and never throws: serve returns a
// ModuleStatus that the caller turns back into its own error.
#pragma once

#include "fieldray/util/module_status.h"
#include "viewer_server.h"

namespace fieldray::viewer {

class HttpModule {
 public:
  virtual ~HttpModule() = default;
  /// serve (viewer_server.h); `exitStatus` is what it returned.
  virtual ModuleStatus serve(const ViewSession& session, const ServerOptions& options,
                             StopSignals& signals, int& exitStatus) const = 0;
};

/// The module's entry point, `extern "C" const HttpModule* fieldray_http_module(const char*
/// buildToken)`: the module when the token is its own build's, else null.
inline constexpr const char* kHttpModuleEntry = "fieldray_http_module";
inline constexpr const char* kHttpModuleFile = "libfieldray_http.so";

/// The module, loaded on first use (thread-safe; plugin_module.h says where it looks).
const HttpModule& httpModule();

}  // namespace fieldray::viewer
