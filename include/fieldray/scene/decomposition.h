// The data-parallel split of docs/design.md §12: N ranks own N slabs of the fitted world,
// cut across the extent's longest axis at planes balanced by the data (the samples of a dense
// grid, which fill the extent evenly; the active leaves of a sparse VDB; the cells of a tet
// mesh). Every rank computes the same planes from the same data.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/scene/scene_data.h"
#include "fieldray/trace/render.h"

namespace fieldray {

struct Decomposition {
  int axis = 2;                ///< fitted-world axis the planes cut
  std::vector<double> planes;  ///< ranks − 1 cuts, ascending
  /// Rank r's slab: [planes[r − 1], planes[r]), unbounded at the ends.
  OwnedSlab slab(int rank) const;
};

/// The axis to cut for an extent (the longest; ties go to the later axis, z before x).
int decompositionAxis(const Vec3d& extentMin, const Vec3d& extentMax);

/// Planes along `axis` that split `weights` (a histogram over [lo, hi], equal bins) into
/// `ranks` parts of (nearly) equal weight.
std::vector<double> balancedPlanes(const std::vector<double>& weights, double lo, double hi,
                                   int ranks);

/// The decomposition of loaded data into `ranks` slabs.
Decomposition decompose(const SceneData& data, int ranks);

/// For a raw field whose longest fitted axis is z (its slowest axis, so that a slab is one
/// byte range of the file): the decomposition from the header alone, before any sample is
/// read, equal widths (the samples fill the extent evenly); nullopt for anything else.
std::optional<Decomposition> decomposeRawField(const SceneDesc& desc, int ranks);

/// The z-slices [k0, k1] that `rank`'s slab reads: its own, and a ghost layer of the lattice
/// step (a segment's end is read past the slab's plane) plus two slices (trilinear samples
/// and gradients).
std::pair<int, int> rawSlabSlices(const SceneDesc& desc, const Decomposition& d, int rank);

/// A slab of a lattice with axis-aligned index axes (not yet fitted, equal widths across the
/// longest axis): the decomposition, and the lattice indices [k0, k1] along its axis that rank's
/// slab and ghost layer (2 samples and 2 lattice steps) need. nullopt for one rank or a rotated
/// lattice.
struct LatticeSlab {
  Decomposition decomposition;
  int k0 = 0, k1 = 0;
};
std::optional<LatticeSlab> latticeSlab(const SceneDesc& desc, const Affine& worldFromIndex,
                                       const int dims[3], const Vec3d& extentMin,
                                       const Vec3d& extentMax, int ranks, int rank);

/// For a dense grid read whole (a format without partial reads: gzip NRRD, SEG-Y, VTK, …) and
/// not yet fitted: the decomposition (equal widths across the longest axis) and `field` cropped
/// in place to `rank`'s slab and ghost layer, keeping the whole grid's extent, so that only the
/// slab stays in memory after the read. nullopt (field untouched) for other fields and for grids
/// whose index axes are not the world's.
std::optional<Decomposition> cropDenseGrid(const SceneDesc& desc, Field& field, int ranks,
                                           int rank);

/// For a sparse VDB: the decomposition from its topology alone (planes balanced by active
/// voxels), before any value is read.
Decomposition decomposeSparseVdb(const SceneDesc& desc, const VdbTopology& topology, int ranks);

/// The world box `rank` reads of a sparse VDB: its slab and a ghost layer of one leaf (the
/// HDDA spans' granularity), three voxels (trilinear samples, gradients, the dilated
/// topology) and two lattice steps; the whole extent across the other axes.
VdbClip vdbSlabClip(const SceneDesc& desc, const VdbTopology& topology, const Decomposition& d,
                    int rank);

}  // namespace fieldray
