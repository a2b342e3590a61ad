// Fields handed over in memory rather than read from a file: the Python module's numpy arrays
// (docs/design.md §10). A lattice is borrowed without a copy when it already is what the
// renderer samples (float32, x fastest, every sample finite); otherwise it is copied once and
// its non-finite samples are replaced as a raw file's are. A mesh is validated as a mesh file's
// cells are (tet_mesh.h), after each tet is turned positive, since arrays from a Delaunay or
// a mesher come in either orientation.
#pragma once

#include <cstdint>
#include <memory>

#include "fieldray/field/grid_field.h"
#include "fieldray/field/tet_mesh_field.h"
#include "fieldray/io/field_desc.h"

namespace fieldray {

/// A grid field over nx·ny·nz float samples, x fastest, that `owner` keeps alive; spacing and
/// origin as a raw file's (world = origin + spacing · index). `desc` names it in errors.
GridField gridFieldFromMemory(int nx, int ny, int nz, const float* samples,
                              std::shared_ptr<const void> owner, const Vec3d& spacing,
                              const Vec3d& origin, const FieldDesc& desc);

/// A tet-mesh field from node coordinates (nodeCount × 3, row-major), tets (tetCount × 4 node
/// indices) and one value per node.
TetMeshField tetMeshFieldFromMemory(const double* points, std::size_t nodeCount,
                                    const std::int64_t* tets, std::size_t tetCount,
                                    const double* values, const FieldDesc& desc);

}  // namespace fieldray
