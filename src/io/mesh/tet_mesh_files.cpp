#include "fieldray/io/mesh/tet_mesh_files.h"

#include "fieldray/io/formats.h"
#include "fieldray/util/error.h"

namespace fieldray {

UnstructuredCells readMeshCells(const std::string& file, const std::string& jsonPath) {
  if (const auto format = formatOfFile(file)) {
    if (format->format == DataFormat::Vtu) return readVtu(file, jsonPath);
    if (format->format == DataFormat::Gmsh) return readGmsh(file, jsonPath);
    if (format->format == DataFormat::LegacyVtk) return readVtkUnstructured(file, jsonPath);
  }
  throw InputError(file, jsonPath,
                   "unknown mesh format \"" + lowerExtension(file) + "\" (use .vtk, .vtu or .msh)");
}

TetMesh loadTetMesh(const std::string& file, const std::string& array,
                    const std::string& jsonPath) {
  return toTetMesh(readMeshCells(file, jsonPath), array, file, jsonPath);
}

TetMeshField loadMeshField(const FieldDesc& desc) {
  return TetMeshField::fromMesh(loadTetMesh(desc.file, desc.array, desc.path + ".file"), desc.file,
                                desc.path);
}

}  // namespace fieldray
