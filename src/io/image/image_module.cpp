// Finding and opening the image module (image_codec.h says why it is a module).
#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "fieldray/io/image/image_codec.h"

namespace fieldray {
namespace fs = std::filesystem;
namespace {

/// The folders to look in, best first: beside the object holding this code (the executable,
/// or the Python extension), then the install layout's lib/fieldray beside bin/, then the
/// build tree (the tests' executables live one or two folders below it).
std::vector<fs::path> moduleCandidates() {
  std::vector<fs::path> folders;
  auto addFolderOf = [&](const fs::path& object) {
    std::error_code ec;
    const fs::path real = fs::canonical(object, ec);
    if (ec) return;
    folders.push_back(real.parent_path());
    folders.push_back(real.parent_path().parent_path() / "lib" / "fieldray");
  };
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&imageCodec), &info) && info.dli_fname && *info.dli_fname)
    addFolderOf(info.dli_fname);
  addFolderOf("/proc/self/exe");  // the main program's dli_fname is only what argv[0] said
#ifdef FIELDRAY_IMAGE_MODULE_BUILD_DIR
  folders.emplace_back(FIELDRAY_IMAGE_MODULE_BUILD_DIR);
#endif
  std::vector<fs::path> files;
  for (const fs::path& folder : folders) files.push_back(folder / kImageModuleFile);
  return files;
}

const ImageCodec* loadCodec() {
  std::string tried;
  for (const fs::path& file : moduleCandidates()) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) continue;
    // Never closed: OpenImageIO keeps threads and caches until the process ends.
    void* module = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      tried += std::string("; ") + ::dlerror();
      continue;
    }
    const auto entry = reinterpret_cast<ImageCodecEntry>(::dlsym(module, kImageCodecEntry));
    const ImageCodec* codec = entry ? entry(kImageCodecAbi) : nullptr;
    if (codec) return codec;
    tried += "; " + file.string() + " is from another fieldray build";
  }
  throw std::runtime_error(std::string("cannot load the image module ") + kImageModuleFile +
                           " (it belongs beside the fieldray binary or in ../lib/fieldray)" +
                           tried);
}

}  // namespace

const ImageCodec& imageCodec() {
  // The process's one loaded module, opened on first use (std::call_once: renders on several
  // threads may reach here together).
  static std::once_flag once;
  static const ImageCodec* codec = nullptr;
  std::call_once(once, [] { codec = loadCodec(); });
  return *codec;
}

}  // namespace fieldray
