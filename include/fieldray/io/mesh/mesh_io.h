// Closed triangle meshes for bounding solids: loading (PLY by fieldray's own reader,
// mesh_ply.h; OBJ, STL, glTF and the other formats assimp reads through assimp, in the readers
// module, readers_module.h) and the checks a bounding surface must pass.
#pragma once

#include <string>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

/// Reads every mesh of a file into one triangle soup (node transforms applied, polygons
/// triangulated). Errors name `file` and `jsonPath`.
TriangleMesh loadTriangleMesh(const std::string& file, const std::string& jsonPath);

/// What checkClosedMesh found and did.
struct MeshReport {
  std::size_t weldedVertices = 0;     ///< vertices merged because their positions are equal
  std::size_t droppedDegenerate = 0;  ///< triangles with a repeated vertex, removed
  bool flipped = false;               ///< the mesh faced inward and was turned outward
  double volume = 0;                  ///< enclosed volume after any flip (> 0)
};

/// Welds vertices with identical positions, drops triangles with a repeated vertex, then
/// requires the mesh to be closed (every edge shared by exactly two triangles) and
/// consistently oriented; an inward-facing mesh is flipped. Throws InputError naming the file
/// and how many edges are open or inconsistent.
MeshReport checkClosedMesh(TriangleMesh& mesh, const std::string& file,
                           const std::string& jsonPath);

}  // namespace fieldray
