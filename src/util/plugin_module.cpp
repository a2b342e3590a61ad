#include "fieldray/util/plugin_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "fieldray/build_token.h"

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
  // The object holding this code: the Python extension's own path. For the executable dladdr
  // gives only what argv[0] said, which may be relative to any folder, so only an absolute
  // path counts; /proc/self/exe names the executable itself.
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&openPluginModule), &info) && info.dli_fname &&
      fs::path(info.dli_fname).is_absolute())
    addFolderOf(info.dli_fname);
  addFolderOf("/proc/self/exe");
#ifdef FIELDRAY_MODULE_BUILD_DIR
  folders.emplace_back(FIELDRAY_MODULE_BUILD_DIR);
#endif
  return folders;
}

}  // namespace

const void* openPluginModule(
    const std::string& fileName, const char* entrySymbol,
    const std::function<const void*(void* entry, const char* buildToken)>& accept) {
  std::string tried;
  for (const fs::path& folder : moduleFolders()) {
    const fs::path file = folder / fileName;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      tried += "; not in " + folder.string();
      continue;
    }
    void* module = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);  // never closed (header)
    if (!module) {
      tried += std::string("; ") + ::dlerror();
      continue;
    }
    void* entry = ::dlsym(module, entrySymbol);
    if (const void* opened = entry ? accept(entry, kBuildToken) : nullptr) return opened;
    ::dlclose(module);
    tried += "; " + file.string() + " is from another fieldray build";
  }
  throw std::runtime_error("cannot load the module " + fileName +
                           " (it belongs beside the fieldray binary or in ../lib/fieldray)" +
                           tried);
}

}  // namespace fieldray
