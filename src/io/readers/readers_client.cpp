// The core's side of the readers module (readers_module.h): opening it, and the loaders the
// rest of the core calls, each one call into the module.
#include "fieldray/io/readers_module.h"
#include "fieldray/util/plugin_module.h"

namespace fieldray {

const ReadersModule& readersModule() {
  return pluginModule<ReadersModule>(kReadersModuleFile, kReadersModuleEntry);
}

GridField loadNrrdField(const FieldDesc& desc) {
  GridField field;
  throwIfFailed(readersModule().loadNrrd(desc, field));
  return field;
}

GridField loadDicomField(const FieldDesc& desc) {
  GridField field;
  throwIfFailed(readersModule().loadDicom(desc, field));
  return field;
}

GridField loadNiftiField(const FieldDesc& desc) {
  GridField field;
  throwIfFailed(readersModule().loadNifti(desc, field));
  return field;
}

GridField loadSegyField(const FieldDesc& desc, const LatticeWindowFn& window) {
  GridField field;
  throwIfFailed(readersModule().loadSegy(desc, window, field));
  return field;
}

SegyGeometry readSegyGeometry(const FieldDesc& desc) {
  SegyGeometry geometry;
  throwIfFailed(readersModule().readSegyGeometry(desc, geometry));
  return geometry;
}

}  // namespace fieldray
