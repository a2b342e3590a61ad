// Private to the VDB module. Resampling a tet-mesh field onto a VDB grid (`fieldray convert MESH
// OUT.vdb --voxel-size H`): voxel (i, j, k) sits at world (i, j, k)·H; a voxel whose centre lies in
// a tet (closed, so shared faces are covered) is active with the exact linear value there; every
// other voxel is inactive background 0, so mesh data can be used by any VDB tool.
#pragma once

#include <openvdb/openvdb.h>

#include "fieldray/field/tet_mesh_field.h"

namespace fieldray::vdb {

/// `field` must be finalized in the mesh's own world (identity fit).
openvdb::FloatGrid::Ptr meshToVdb(const TetMeshField& field, double voxelSize);

}  // namespace fieldray::vdb
