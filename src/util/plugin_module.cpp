#include "fieldray/util/plugin_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace fieldray {
namespace fs = std::filesystem;
namespace {

/// The folders to look in, best first (plugin_module.h).
std::vector<fs::path> moduleFolders() {
  std::vector<fs::path> folders;
  auto addFolderOf = [&](const fs::path& object) {
    std::error_code ec;
    const fs::path real = fs::canonical(object, ec);
    if (ec) return;
    folders.push_back(real.parent_path());
    folders.push_back(real.parent_path().parent_path() / "lib" / "fieldray");
  };
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&openPluginModule), &info) && info.dli_fname &&
      *info.dli_fname)
    addFolderOf(info.dli_fname);
  addFolderOf("/proc/self/exe");  // the main program's dli_fname is only what argv[0] said
#ifdef FIELDRAY_MODULE_BUILD_DIR
  folders.emplace_back(FIELDRAY_MODULE_BUILD_DIR);
#endif
  return folders;
}

}  // namespace

const void* openPluginModule(const std::string& fileName, const char* entrySymbol,
                             const std::function<const void*(void* entry)>& accept) {
  std::string tried;
  for (const fs::path& folder : moduleFolders()) {
    const fs::path file = folder / fileName;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) continue;
    void* module = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);  // never closed (header)
    if (!module) {
      tried += std::string("; ") + ::dlerror();
      continue;
    }
    void* entry = ::dlsym(module, entrySymbol);
    if (const void* opened = entry ? accept(entry) : nullptr) return opened;
    tried += "; " + file.string() + " is from another fieldray build";
  }
  throw std::runtime_error("cannot load the module " + fileName +
                           " (it belongs beside the fieldray binary or in ../lib/fieldray)" +
                           tried);
}

}  // namespace fieldray
