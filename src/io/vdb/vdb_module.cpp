// The VDB module's entry point (vdb_module.h): each call runs its vdb_impl.h function and turns
// whatever it throws into a ModuleStatus, so no exception crosses into the core.
#include <cstring>

#include "fieldray/build_token.h"
#include "fieldray/util/module_status.h"
#include "vdb_impl.h"

namespace fieldray::vdb {
namespace {

class OpenVdbModule final : public VdbModule {
 public:
  ModuleStatus check(const std::string& file, const std::string& jsonPath) const override {
    return guardedCall([&] { checkFile(file, jsonPath); });
  }
  ModuleStatus loadDense(const FieldDesc& desc, GridField& out) const override {
    return guardedCall([&] { out = loadDenseField(desc); });
  }
  ModuleStatus loadSparse(const FieldDesc& desc, const VdbClip* clip,
                          SparseGridField& out) const override {
    return guardedCall([&] { out = loadSparseField(desc, clip); });
  }
  ModuleStatus readTopology(const FieldDesc& desc, std::optional<VdbTopology>& out) const override {
    return guardedCall([&] { out = vdb::readTopology(desc); });
  }
  ModuleStatus describe(const std::string& file, std::string& text) const override {
    return guardedCall([&] { describeFile(file, text); });
  }
  ModuleStatus defaultGrid(const std::string& file, std::string& name,
                           bool& levelSet) const override {
    return guardedCall([&] { levelSet = vdb::defaultGrid(file, name); });
  }
  ModuleStatus convertRaw(const FieldDesc& raw, const VdbWrite& write,
                          VdbWritten& out) const override {
    return guardedCall([&] { out = vdb::convertRaw(raw, write); });
  }
  ModuleStatus convertDense(GridField& field, const VdbWrite& write,
                            VdbWritten& out) const override {
    return guardedCall([&] { out = vdb::convertDense(field, write); });
  }
  ModuleStatus convertMesh(const TetMeshField& field, const VdbWrite& write,
                           VdbWritten& out) const override {
    return guardedCall([&] { out = vdb::convertMesh(field, write); });
  }
  ModuleStatus mergeFiles(const std::vector<std::string>& parts, const std::string& file,
                          const std::string& outputName, bool half) const override {
    return guardedCall([&] { vdb::mergeFiles(parts, file, outputName, half); });
  }
};

}  // namespace
}  // namespace fieldray::vdb

extern "C" __attribute__((visibility("default"))) const fieldray::VdbModule* fieldray_vdb_module(
    const char* buildToken) {
  static const fieldray::vdb::OpenVdbModule module;
  return std::strcmp(buildToken, fieldray::kBuildToken) == 0 ? &module : nullptr;
}
