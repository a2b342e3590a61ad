// The readers module's entry point (readers_module.h): each call runs its readers_impl.h
// function and turns whatever it throws into a ModuleStatus, so no exception crosses into the
// core.
#include "fieldray/io/readers_module.h"

#include <cstring>

#include "fieldray/build_token.h"
#include "readers_impl.h"

namespace fieldray::readers {
namespace {

class LibraryReaders final : public ReadersModule {
 public:
  ModuleStatus readAssimpMesh(const std::string& file, const std::string& jsonPath,
                              TriangleMesh& out) const override {
    return guardedCall([&] { out = readers::readAssimpMesh(file, jsonPath); });
  }
  ModuleStatus loadNrrd(const FieldDesc& desc, GridField& out) const override {
    return guardedCall([&] { out = readers::loadNrrd(desc); });
  }
  ModuleStatus loadDicom(const FieldDesc& desc, GridField& out) const override {
    return guardedCall([&] { out = readers::loadDicom(desc); });
  }
  ModuleStatus loadNifti(const FieldDesc& desc, GridField& out) const override {
    return guardedCall([&] { out = readers::loadNifti(desc); });
  }
  ModuleStatus loadSegy(const FieldDesc& desc, const LatticeWindowFn& window,
                        GridField& out) const override {
    return guardedCall([&] { out = readers::loadSegy(desc, window); });
  }
  ModuleStatus readSegyGeometry(const FieldDesc& desc, SegyGeometry& out) const override {
    return guardedCall([&] { out = readers::readSegyGeometry(desc); });
  }
};

}  // namespace
}  // namespace fieldray::readers

extern "C" __attribute__((visibility("default"))) const fieldray::ReadersModule*
fieldray_readers_module(const char* buildToken) {
  static const fieldray::readers::LibraryReaders module;
  return std::strcmp(buildToken, fieldray::kBuildToken) == 0 ? &module : nullptr;
}
