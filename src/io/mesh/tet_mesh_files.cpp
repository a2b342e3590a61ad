#include "fieldray/io/mesh/tet_mesh_files.h"

#include <algorithm>
#include <cmath>

#include "fieldray/io/formats.h"
#include "fieldray/io/volume/field_loaders.h"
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
  TetMesh mesh = loadTetMesh(desc.file, desc.array, desc.path + ".file");
  // field.value: the magnitude at the nodes, interpolated linearly in each tet as the values are.
  const auto [lo, hi] = std::minmax_element(mesh.values.begin(), mesh.values.end());
  if (lo != mesh.values.end() && magnitudeOf(desc, *lo, *hi, fieldInfoFromName(mesh.arrayName))) {
    for (double& v : mesh.values) v = std::abs(v);
    mesh.magnitude = true;
  }
  return TetMeshField::fromMesh(std::move(mesh), desc.file, desc.path);
}

}  // namespace fieldray
