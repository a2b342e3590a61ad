// The one dispatch from a field description to its grid loader (scene building and convert).
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"

namespace fieldray {

GridField loadGridField(const FieldDesc& desc) {
  switch (desc.type) {
    case FieldDesc::Type::Raw:
      return loadRawField(desc);
    case FieldDesc::Type::Vdb:
      return loadVdbField(desc);
    case FieldDesc::Type::Nrrd:
      return loadNrrdField(desc);
    case FieldDesc::Type::Vtk:
      return loadVtkField(desc);
    case FieldDesc::Type::Vti:
      return loadVtiField(desc);
    case FieldDesc::Type::Segy:
      return loadSegyField(desc);
    case FieldDesc::Type::Mhd:
      return loadMhdField(desc);
    case FieldDesc::Type::Charges:
    case FieldDesc::Type::Mesh:
      break;
  }
  throw InputError(desc.file, desc.path + ".type", "not a grid field");
}

}  // namespace fieldray
