// Private to the VDB module: ActiveSpans (fieldray/field/active_spans.h) over an OpenVDB grid.
#pragma once

#include <openvdb/openvdb.h>

#include "fieldray/field/active_spans.h"

namespace fieldray::vdb {

/// The grid's active topology dilated by one voxel in all 26 directions: every point where
/// trilinear interpolation reads an active voxel lies in one of its voxels' cells.
openvdb::BoolGrid::Ptr dilatedTopology(const openvdb::FloatGrid& grid);

/// Adds to a tree without active tiles, as inactive leaves with no value buffer (OpenVDB's
/// PartialCreate), the leaves that dilatedTopology() would hold and the tree does not: then the
/// tree's leaves are the dilated topology, and makeLeafActiveSpans walks it with no second
/// tree. Nothing may read the added leaves' values afterwards. Returns how many.
std::size_t addDilatedLeaves(openvdb::FloatTree& tree);

/// Spans over dilatedTopology(grid), or over a topology it made (shared, not copied).
/// `localOrigin` is the VDB index coordinate of local index (0, 0, 0). The walk is in index
/// space, so voxels need not be cubes.
std::unique_ptr<ActiveSpans> makeActiveSpans(const openvdb::FloatGrid& grid,
                                             const openvdb::Coord& localOrigin);
std::unique_ptr<ActiveSpans> makeActiveSpans(openvdb::BoolGrid::ConstPtr dilated,
                                             const openvdb::Coord& localOrigin);

/// Spans over the grid's own leaves (after addDilatedLeaves), in its own index space.
std::unique_ptr<ActiveSpans> makeLeafActiveSpans(openvdb::FloatGrid::ConstPtr grid);

}  // namespace fieldray::vdb
