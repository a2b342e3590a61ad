// The core's side of the VDB module (vdb_module.h): opening it, and the loaders and checks the
// rest of the core calls, each one call into the module.
#include "fieldray/io/vdb/vdb_check.h"
#include "fieldray/io/vdb/vdb_module.h"
#include "fieldray/util/plugin_module.h"

namespace fieldray {

const VdbModule& vdbModule() { return pluginModule<VdbModule>(kVdbModuleFile, kVdbModuleEntry); }

void checkVdbFile(const std::string& file, const std::string& jsonPath) {
  throwIfFailed(vdbModule().check(file, jsonPath));
}

GridField loadVdbField(const FieldDesc& desc) {
  GridField field;
  throwIfFailed(vdbModule().loadDense(desc, field));
  return field;
}

SparseGridField loadSparseVdbField(const FieldDesc& desc, const VdbClip* clip) {
  SparseGridField field;
  throwIfFailed(vdbModule().loadSparse(desc, clip, field));
  return field;
}

std::optional<VdbTopology> readVdbTopology(const FieldDesc& desc) {
  std::optional<VdbTopology> topology;
  throwIfFailed(vdbModule().readTopology(desc, topology));
  return topology;
}

}  // namespace fieldray
