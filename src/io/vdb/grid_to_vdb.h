// Private to the VDB module. Grids to OpenVDB float grids for `fieldray convert`. Values
// are stored unchanged unless `normalize` asks for ρ = clamp((v − lo)/(hi − lo), 0, 1); voxels
// within `tolerance` of the background 0 become inactive and the tree is pruned. Three routes:
//  - a dense GridField (every reader), copied with OpenVDB's copyFromDense;
//  - a raw file streamed in slabs one leaf deep, so no dense copy of the volume is ever held
//    (peak memory: the grid plus two slabs);
//  - resampling onto voxels of another size (OpenVDB's resampleToMatch, trilinear).
#pragma once

#include <openvdb/openvdb.h>

#include <optional>

#include "fieldray/field/grid_field.h"
#include "fieldray/io/field_desc.h"

namespace fieldray::vdb {

struct VdbConversion {
  float tolerance = 0;
  bool normalize = false;
  std::optional<ValueRange> range;  ///< for normalize and the recorded range; default the data's
};

/// A converted grid and what its metadata and report need.
struct ConvertedGrid {
  openvdb::FloatGrid::Ptr grid;
  openvdb::CoordBBox extent;  ///< the source's extent in the grid's index space
  double lo = 0, hi = 0;  ///< the value range recorded (the data's, --range, or [0, 1] normalised)
  std::size_t denseVoxels = 0;
};

/// OpenVDB's linear transform of an index → world affine map.
openvdb::math::Transform::Ptr vdbTransform(const Affine& worldFromIndex);

ConvertedGrid denseToVdb(GridField& field, const VdbConversion& options);

/// A raw file straight to VDB; nullopt when it holds non-finite values (the caller then
/// takes the dense route, which replaces them by the finite extremes).
std::optional<ConvertedGrid> rawToVdb(const FieldDesc& raw, const VdbConversion& options);

/// Resamples onto axis-aligned voxels of size h in the same world (trilinear); the extent
/// becomes the voxels whose centres lie in the source's extent box. InputError naming `file`
/// before anything is allocated when that box would hold more than kMaxGridSamples voxels.
void resampleVdb(ConvertedGrid& converted, double h, const std::string& file);

}  // namespace fieldray::vdb
