// Finite-element mesh files (docs/design.md §8): the readers of the cell formats, and a file
// read straight into the tetrahedra the mesh field integrates (field/tet_mesh.h's toTetMesh).
#pragma once

#include <cmath>
#include <string>

#include "fieldray/field/tet_mesh.h"
#include "fieldray/field/tet_mesh_field.h"
#include "fieldray/io/field_desc.h"

namespace fieldray {

/// Reads a mesh file by its extension: `.vtk` (legacy UNSTRUCTURED_GRID, ASCII or binary),
/// `.vtu` (VTK XML: ascii, base64, zlib, appended), `.msh` (Gmsh 2.2 and 4.1, ASCII).
UnstructuredCells readMeshCells(const std::string& file, const std::string& jsonPath);
UnstructuredCells readVtkUnstructured(const std::string& file, const std::string& jsonPath);
UnstructuredCells readVtu(const std::string& file, const std::string& jsonPath);
UnstructuredCells readGmsh(const std::string& file, const std::string& jsonPath);

/// Whether a cell-list entry read as a double may be converted to an integer index: converting
/// one beyond int64 is undefined, so the readers refuse what this rejects (the check against the
/// points comes later, on the integers).
inline bool fitsCellIndex(double v) { return std::abs(v) < 9e18; }

/// True when `file` is a legacy VTK file whose DATASET is UNSTRUCTURED_GRID.
bool isVtkUnstructured(const std::string& file);

/// readMeshCells + toTetMesh.
TetMesh loadTetMesh(const std::string& file, const std::string& array, const std::string& jsonPath);

/// A finite-element mesh (`.vtk` UNSTRUCTURED_GRID, `.vtu`, `.msh`) as linear tets with the
/// point scalar desc.array (tet_mesh.h says how other cells and cell data are converted).
TetMeshField loadMeshField(const FieldDesc& desc);

}  // namespace fieldray
