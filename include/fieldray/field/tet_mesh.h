// Finite-element meshes as plain data: what the mesh readers produce and the tet
// walk consumes. A reader fills UnstructuredCells with the file's points, cells (VTK cell
// type numbers and node lists, Gmsh types mapped onto them) and named arrays; toTetMesh then
// turns every 3D cell into linear tetrahedra and chooses one scalar at the nodes:
//  - linear tets as they are; quadratic tets (VTK 24) and the other quadratic cells by their
//    corner nodes (the field is rendered piecewise-linear over the corners);
//  - hexahedra, voxels and wedges by a fan from an added centre node (value: the mean of the
//    corners) to their faces, quads split along the diagonal through their lowest node number,
//    so neighbouring cells split a shared face the same way and the tets stay conforming;
//    pyramids into two tets along the same diagonal of their base;
//  - cell data becomes node data: each node takes the mean over the cells that use it.
// 0D to 2D cells (Gmsh's boundary lines and triangles) are skipped and counted.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

/// One mesh as read from a file, before tetrahedralisation. Coordinates are the file's own.
struct UnstructuredCells {
  std::vector<Vec3d> points;
  std::vector<std::int64_t> connectivity;  ///< the node indices of every cell, one after the other
  std::vector<std::int64_t> offsets;       ///< cell c uses connectivity[offsets[c] .. offsets[c+1])
  std::vector<std::uint8_t> types;         ///< VTK cell type of every cell
  struct Array {
    std::string name;
    bool perCell = false;
    std::vector<double> values;  ///< one per point or per cell (a tuple's magnitude)
    int components = 1;          ///< as stored in the file (`info` lists them)
  };
  std::vector<Array> arrays;
  std::size_t cellCount() const { return types.size(); }
};

/// A mesh of linear tetrahedra with one scalar per node, in the file's coordinates.
struct TetMesh {
  std::vector<Vec3d> nodes;
  std::vector<double> values;                     ///< per node
  std::vector<std::array<std::int32_t, 4>> tets;  ///< positively oriented (VTK's convention)
  std::string arrayName;
  bool arrayWasPerCell = false;
  bool magnitude = false;  ///< values are |v| of the array's (field.value)
  std::vector<std::string> notes;  ///< what the conversion did, for `fieldray info`
  /// Flaws of the file that were repaired (inverted, degenerate, duplicate or overlapping
  /// tets), each with its count: a warning at every load, and listed by `fieldray info`.
  std::vector<std::string> repairs;
};

/// Tetrahedralises `cells` (see the file comment) and picks the point scalar `array`
/// (empty: the first array, point arrays before cell arrays). Throws InputError naming
/// `file` and `jsonPath` for indices out of range, unsupported cells and non-finite
/// coordinates; inverted tets are turned over and degenerate ones dropped (TetMesh::repairs).
TetMesh toTetMesh(UnstructuredCells cells, const std::string& array, const std::string& file,
                  const std::string& jsonPath);
}  // namespace fieldray
