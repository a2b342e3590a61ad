// Finding and opening fieldray's own shared-object modules (docs/design.md §6, "Start-up"):
// libfieldray_image.so (OpenImageIO), libfieldray_vdb.so (OpenVDB), libfieldray_readers.so
// (assimp, teem, segyio) and libfieldray_http.so (libmicrohttpd). Each keeps libraries whose
// loading and symbol binding cost every process milliseconds to tens of milliseconds off the
// path of the commands that do not need them. A module is opened with dlopen the first time it is
// needed and never closed (the libraries keep threads and caches until the process ends).
//
// fieldray's own types cross between the core and a module, so a module accepts only the core
// of its own build: its entry point `const Module* entry(const char* buildToken)` returns null
// unless the token (made once per build tree by CMake, cmake/build_token.h.in) is its own.
#pragma once

#include <functional>
#include <mutex>
#include <string>

namespace fieldray {

/// Opens the first module file named `fileName` that loads and whose `entrySymbol`, given to
/// `accept` with this build's token, yields non-null (null: another build; that file is closed
/// again). Looks beside the shared object holding this code (the Python extension) or the
/// executable, then in its ../lib/fieldray (the install layout), then in the build tree (where
/// the tests' executables find it). Throws std::runtime_error naming each place tried and why
/// it was passed over when none does.
const void* openPluginModule(
    const std::string& fileName, const char* entrySymbol,
    const std::function<const void*(void* entry, const char* buildToken)>& accept);

/// The process's one `Module`, opened on the first call (std::call_once: renders on several
/// threads may get here together).
template <class Module>
const Module& pluginModule(const char* fileName, const char* entrySymbol) {
  static std::once_flag once;
  static const Module* module = nullptr;
  std::call_once(once, [&] {
    module = static_cast<const Module*>(
        openPluginModule(fileName, entrySymbol, [](void* entry, const char* buildToken) {
          using Entry = const Module* (*)(const char*);
          return static_cast<const void*>(reinterpret_cast<Entry>(entry)(buildToken));
        }));
  });
  return *module;
}

}  // namespace fieldray
