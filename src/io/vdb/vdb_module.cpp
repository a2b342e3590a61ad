// The VDB module's entry point (vdb_module.h): each call runs its vdb_impl.h function and turns
// whatever it throws into a VdbStatus, so no exception crosses into the core.
#include <cstring>
#include <exception>
#include <new>

#include "fieldray/build_token.h"
#include "fieldray/util/error.h"
#include "vdb_impl.h"

namespace fieldray::vdb {
namespace {

template <class F>
VdbStatus guarded(F&& body) noexcept {
  VdbStatus status;
  try {
    body();
  } catch (const InputError& e) {
    status.kind = VdbStatus::Kind::Input;
    status.file = e.file();
    status.jsonPath = e.jsonPath();
    status.message = e.message();
  } catch (const std::bad_alloc&) {
    status.kind = VdbStatus::Kind::OutOfMemory;
  } catch (const std::exception& e) {
    status.kind = VdbStatus::Kind::Internal;
    status.message = e.what();
  } catch (...) {
    status.kind = VdbStatus::Kind::Internal;
    status.message = "unknown exception in the VDB module";
  }
  return status;
}

class OpenVdbModule final : public VdbModule {
 public:
  VdbStatus check(const std::string& file, const std::string& jsonPath) const override {
    return guarded([&] { checkFile(file, jsonPath); });
  }
  VdbStatus loadDense(const FieldDesc& desc, GridField& out) const override {
    return guarded([&] { out = loadDenseField(desc); });
  }
  VdbStatus loadSparse(const FieldDesc& desc, const VdbClip* clip,
                       SparseGridField& out) const override {
    return guarded([&] { out = loadSparseField(desc, clip); });
  }
  VdbStatus readTopology(const FieldDesc& desc, std::optional<VdbTopology>& out) const override {
    return guarded([&] { out = vdb::readTopology(desc); });
  }
  VdbStatus describe(const std::string& file, std::string& text) const override {
    return guarded([&] { describeFile(file, text); });
  }
  VdbStatus checkLevelSet(const std::string& file, bool fog) const override {
    return guarded([&] { vdb::checkLevelSet(file, fog); });
  }
  VdbStatus convertRaw(const FieldDesc& raw, const VdbWrite& write,
                       VdbWritten& out) const override {
    return guarded([&] { out = vdb::convertRaw(raw, write); });
  }
  VdbStatus convertDense(GridField& field, const VdbWrite& write, VdbWritten& out) const override {
    return guarded([&] { out = vdb::convertDense(field, write); });
  }
  VdbStatus convertMesh(const TetMeshField& field, const VdbWrite& write,
                        VdbWritten& out) const override {
    return guarded([&] { out = vdb::convertMesh(field, write); });
  }
  VdbStatus mergeFiles(const std::vector<std::string>& parts, const std::string& file,
                       const std::string& outputName, bool half) const override {
    return guarded([&] { vdb::mergeFiles(parts, file, outputName, half); });
  }
};

}  // namespace
}  // namespace fieldray::vdb

extern "C" __attribute__((visibility("default"))) const fieldray::VdbModule* fieldray_vdb_module(
    const char* buildToken) {
  static const fieldray::vdb::OpenVdbModule module;
  return std::strcmp(buildToken, fieldray::kBuildToken) == 0 ? &module : nullptr;
}
