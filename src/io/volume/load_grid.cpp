// The one dispatch from a field description to its grid loader (scene building and convert).
#include <filesystem>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"

namespace fieldray {

void checkFieldFile(const FieldDesc& desc) {
  if (desc.type == FieldDesc::Type::Charges || desc.file.empty()) return;
  std::error_code ec;
  const auto status = std::filesystem::status(desc.file, ec);
  if (ec || status.type() == std::filesystem::file_type::not_found) return;
  if (status.type() == std::filesystem::file_type::directory) {
    if (desc.type == FieldDesc::Type::Dicom) return;  // a series is a folder
    throw InputError(desc.file, desc.path + ".file", "is a directory, not a data file");
  }
  if (status.type() != std::filesystem::file_type::regular)
    throw InputError(desc.file, desc.path + ".file", "not a regular file");
}

GridField loadGridField(const FieldDesc& desc) {
  checkFieldFile(desc);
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
    case FieldDesc::Type::Nifti:
      return loadNiftiField(desc);
    case FieldDesc::Type::Dicom:
      return loadDicomField(desc);
    case FieldDesc::Type::Charges:
    case FieldDesc::Type::Mesh:
      break;
  }
  throw InputError(desc.file, desc.path + ".type", "not a grid field");
}

}  // namespace fieldray
