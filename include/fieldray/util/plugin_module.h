// Finding and opening fieldray's own shared-object modules (docs/design.md §6, "Start-up"):
// libfieldray_image.so (OpenImageIO) and libfieldray_vdb.so (OpenVDB). Each keeps a library
// whose load-time symbol binding costs every process tens of milliseconds off the path of the
// commands that do not need it. A module is opened with dlopen the first time it is needed and
// never closed (the libraries keep threads and caches until the process ends).
#pragma once

#include <functional>
#include <mutex>
#include <string>

namespace fieldray {

/// Opens the first module file named `fileName` that loads and whose `entrySymbol`, given to
/// `accept`, yields non-null (accept calls the entry with its ABI number; null: another build).
/// Looks beside the object holding this code (the executable, or the Python extension), then in
/// its ../lib/fieldray (the install layout), then in the build tree (where the tests'
/// executables find it). Throws std::runtime_error naming what was tried when none does.
const void* openPluginModule(const std::string& fileName, const char* entrySymbol,
                             const std::function<const void*(void* entry)>& accept);

/// The process's one `Module` (the interface an entry `const Module* entry(int abi)` returns),
/// opened on the first call (std::call_once: renders on several threads may get here together).
template <class Module>
const Module& pluginModule(const char* fileName, const char* entrySymbol, int abi) {
  static std::once_flag once;
  static const Module* module = nullptr;
  std::call_once(once, [&] {
    module = static_cast<const Module*>(openPluginModule(fileName, entrySymbol, [abi](void* entry) {
      return static_cast<const void*>(reinterpret_cast<const Module* (*)(int)>(entry)(abi));
    }));
  });
  return *module;
}

}  // namespace fieldray
