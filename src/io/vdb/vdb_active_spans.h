// Private to the VDB module: ActiveSpans (fieldray/field/active_spans.h) over an OpenVDB grid.
#pragma once

#include <openvdb/openvdb.h>

#include "fieldray/field/active_spans.h"

namespace fieldray::vdb {

/// `localOrigin` is the VDB index coordinate of local index (0, 0, 0). Returns nullptr when the
/// grid's voxels are not uniform (OpenVDB's intersector requires it): then rays are marched
/// through the whole extent.
std::unique_ptr<ActiveSpans> makeActiveSpans(const openvdb::FloatGrid& grid,
                                             const openvdb::Coord& localOrigin);

/// The grid's active topology dilated by one voxel in all 26 directions: every point where
/// trilinear interpolation reads an active voxel lies in one of its voxels' cells.
openvdb::BoolGrid::Ptr dilatedTopology(const openvdb::FloatGrid& grid);

/// As above, from a topology dilatedTopology() made (shared, not copied).
std::unique_ptr<ActiveSpans> makeActiveSpans(openvdb::BoolGrid::Ptr dilated,
                                             const openvdb::Coord& localOrigin);

}  // namespace fieldray::vdb
