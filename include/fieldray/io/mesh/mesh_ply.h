// PLY meshes read by fieldray's own reader (src/io/mesh/mesh_ply.cpp says why not assimp).
#pragma once

#include <string>

#include "fieldray/math/geometry.h"

namespace fieldray {

/// True when the file starts with PLY's magic line ("ply"), whatever its name.
bool isPlyFile(const std::string& file);

/// Reads the vertex element's x, y, z and the face element's vertex_indices (or vertex_index)
/// lists of an ASCII or binary PLY; polygons become triangle fans and every other element or
/// property is skipped. Throws InputError naming `file` and `jsonPath` on anything that does not
/// add up (counts past the file's end, indices past the vertices, unknown types).
TriangleMesh loadPlyMesh(const std::string& file, const std::string& jsonPath);

}  // namespace fieldray
