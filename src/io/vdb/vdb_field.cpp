// VDB grids as fields. SparseGridField (the default): the leaves of the grid's dilated
// topology become bricks (brick_samples.h), memory in proportion to the active voxels.
// GridField (`"storage": "dense"`, and convert): the grid copied to a dense lattice over its
// extent. Either way the dilated topology drives HDDA empty-space skipping (vdb_active_spans.cpp)
// and the extent is the trilinear field's support, the active box grown by one voxel.
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <optional>

#include "fieldray/util/error.h"
#include "fieldray/util/memory_budget.h"
#include "vdb_active_spans.h"
#include "vdb_impl.h"

namespace fieldray::vdb {
std::string defaultGridName(openvdb::io::File& file) {
  // Houdini's and Blender's caches name the smoke "density" among grids such as color_r,
  // flame, temperature and velocity, some of them empty; else the first float grid with
  // active voxels (OpenVDB records the count in each grid's file metadata), else the first.
  std::string first, firstActive;
  for (auto it = file.beginName(); it != file.endName(); ++it) {
    const openvdb::GridBase::Ptr meta = file.readGridMetadata(*it);
    if (!meta->isType<openvdb::FloatGrid>()) continue;
    if (*it == "density") return *it;
    if (first.empty()) first = *it;
    const auto count = meta->getMetadata<openvdb::Int64Metadata>("file_voxel_count");
    if (firstActive.empty() && (!count || count->value() > 0)) firstActive = *it;
  }
  return firstActive.empty() ? first : firstActive;
}

namespace {

/// The float grid of desc: whole, or only the voxels in a world box (OpenVDB's clipped read),
/// or with its leaf values left on disk until touched (delayLoad: the topology alone).
openvdb::FloatGrid::Ptr readFloatGrid(const FieldDesc& desc, const openvdb::BBoxd* clip = nullptr,
                                      bool delayLoad = false) {
  initializeOpenVdb();
  checkFile(desc.file, desc.path + ".file");
  try {
    openvdb::io::File file(desc.file);
    file.open(delayLoad);
    openvdb::GridBase::Ptr base;
    if (!desc.grid.empty()) {
      if (!file.hasGrid(desc.grid)) {
        std::string names;
        for (auto it = file.beginName(); it != file.endName(); ++it)
          names += (names.empty() ? "" : ", ") + *it;
        throw InputError(desc.file, desc.path + ".grid",
                         "no grid named \"" + desc.grid + "\" (the file has: " + names + ")");
      }
      base = clip ? file.readGrid(desc.grid, *clip) : file.readGrid(desc.grid);
    } else {
      const std::string name = defaultGridName(file);
      if (name.empty())
        throw InputError(desc.file, desc.path + ".file", "the file has no float grid");
      base = clip ? file.readGrid(name, *clip) : file.readGrid(name);
    }
    file.close();
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid)
      throw InputError(
          desc.file, desc.path + ".grid",
          "grid \"" + base->getName() + "\" holds " + base->valueType() + ", not float");
    return grid;
  } catch (const openvdb::Exception& e) {
    throw InputError(desc.file, desc.path + ".file", std::string("cannot read VDB: ") + e.what());
  }
}

/// OpenVDB's exceptions while a file's grid is read and prepared (a singular transform, a
/// value it cannot convert) are that file's errors.
template <class F>
auto vdbErrorsAsInput(const FieldDesc& desc, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const openvdb::Exception& e) {
    throw InputError(desc.file, desc.path + ".file", std::string("cannot read VDB: ") + e.what());
  }
}

/// A grid read and made ready for either sampler: level sets as fog, inactive values the
/// background, the extent (its support, or the source's recorded one), the finite range.
struct PreparedGrid {
  openvdb::FloatGrid::Ptr grid;
  openvdb::CoordBBox extent;  ///< index box of the samples the field spans
  double lo, hi;              ///< finite min and max of the active values
  ValueRange valueRange;      ///< the default normalisation
  Affine worldFromIndex;      ///< of the VDB index space
};

PreparedGrid prepareGrid(const FieldDesc& desc, const VdbClip* clip = nullptr) {
  PreparedGrid p;
  openvdb::BBoxd box;
  if (clip)
    box =
        openvdb::BBoxd(openvdb::Vec3d(clip->worldMin.x(), clip->worldMin.y(), clip->worldMin.z()),
                       openvdb::Vec3d(clip->worldMax.x(), clip->worldMax.y(), clip->worldMax.z()));
  p.grid = readFloatGrid(desc, clip ? &box : nullptr);
  openvdb::FloatGrid& grid = *p.grid;
  if (!grid.transform().isLinear())
    throw InputError(desc.file, desc.path + ".grid", "grid has a non-linear (frustum) transform");
  if (grid.getGridClass() == openvdb::GRID_LEVEL_SET) {
    // Level set → fog volume: inside = 1, outside = 0, a linear ramp across the interior
    // half of the narrow band (OpenVDB's sdfToFogVolume); the exterior becomes inactive.
    openvdb::tools::sdfToFogVolume(grid);
  }
  if (grid.activeVoxelCount() == 0 && !clip)  // a slab of a grid may hold none
    throw InputError(desc.file, desc.path + ".grid",
                     "grid \"" + grid.getName() + "\" has no active voxels");

  // docs/design.md §2: values at inactive voxels (and inactive tiles) are the background.
  const float background = grid.background();
  for (auto it = grid.tree().beginValueOff(); it; ++it) it.setValue(background);

  // The extent is the support of the trilinear field: the active voxels' box grown by one
  // voxel on every side, where interpolation reaches the background. A grid written by
  // `fieldray convert` records its source's extent instead.
  p.extent = grid.evalActiveVoxelBoundingBox();
  p.extent.expand(1);
  const auto extentMin = grid.getMetadata<openvdb::Vec3IMetadata>("fieldray:extent_min");
  const auto extentMax = grid.getMetadata<openvdb::Vec3IMetadata>("fieldray:extent_max");
  if (extentMin && extentMax) {
    p.extent =
        openvdb::CoordBBox(openvdb::Coord(extentMin->value()), openvdb::Coord(extentMax->value()));
    if (p.extent.empty())
      throw InputError(desc.file, desc.path + ".grid", "fieldray:extent metadata is empty");
  }

  p.lo = INFINITY;
  p.hi = -INFINITY;
  for (auto it = grid.tree().cbeginValueOn(); it; ++it) {
    const float v = *it;
    if (!std::isfinite(v)) continue;
    p.lo = std::min(p.lo, double(v));
    p.hi = std::max(p.hi, double(v));
  }
  if (!(p.lo <= p.hi) && !clip)
    throw InputError(desc.file, desc.path + ".grid", "grid has no finite active value");
  // A grid from `fieldray convert` records its source's range: the default normalisation then
  // matches the source's (whose inactive zeros count towards its min).
  p.valueRange = {p.lo, p.hi};
  if (const auto recorded = grid.getMetadata<openvdb::Vec2DMetadata>("fieldray:value_range")) {
    if (recorded->value()[1] > recorded->value()[0])
      p.valueRange = {recorded->value()[0], recorded->value()[1]};
  }

  if (clip) {  // the whole grid's extent, so that the fit and S are the single process's
    p.extent = openvdb::CoordBBox(openvdb::Coord(int(clip->extentMin.x()), int(clip->extentMin.y()),
                                                 int(clip->extentMin.z())),
                                  openvdb::Coord(int(clip->extentMax.x()), int(clip->extentMax.y()),
                                                 int(clip->extentMax.z())));
  }
  const openvdb::math::Mat4d m = grid.transform().baseMap()->getAffineMap()->getMat4();
  for (int r = 0; r < 3; ++r)  // OpenVDB's Mat4 acts on row vectors: world = index · M
    for (int c = 0; c < 3; ++c) p.worldFromIndex.linear(r, c) = m(c, r);
  p.worldFromIndex.offset = Vec3d(m(3, 0), m(3, 1), m(3, 2));
  return p;
}

Vec3d toVec3d(const openvdb::Coord& c) { return Vec3d(c.x(), c.y(), c.z()); }

}  // namespace

GridField loadDenseField(const FieldDesc& desc) {
  return vdbErrorsAsInput(desc, [&] {
    PreparedGrid p = prepareGrid(desc);
    const openvdb::FloatGrid& grid = *p.grid;
    const openvdb::CoordBBox& extent = p.extent;
    const openvdb::Coord size = extent.dim();  // voxel centres per axis
    const double count = double(size.x() + 1) * (size.y() + 1) * (size.z() + 1);
    checkGridSamples(count, desc.file, desc.path + ".storage");  // "sparse" has no such limit

    GridField field;
    field.samples = DenseSamples(size.x() + 1, size.y() + 1, size.z() + 1, grid.background());
    const openvdb::CoordBBox padded(extent.min(), extent.max().offsetBy(1));
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(padded, field.samples.data());
    openvdb::tools::copyToDense(grid, dense);
    replaceNonFinite(field.samples.data(), field.samples.size(), p.lo, p.hi);
    field.valueRange = p.valueRange;
    field.extentMax = Vec3d(size.x() - 1, size.y() - 1, size.z() - 1);
    // Local index 0 is the extent's minimum.
    field.worldFromIndex =
        p.worldFromIndex.after(Affine::scaleTranslate(Vec3d(1, 1, 1), toVec3d(extent.min())));
    field.activeSpans = makeActiveSpans(grid, extent.min());
    return field;
  });
}

std::optional<VdbTopology> readTopology(const FieldDesc& desc) {
  return vdbErrorsAsInput(desc, [&]() -> std::optional<VdbTopology> {
    const openvdb::FloatGrid::Ptr grid = readFloatGrid(desc, nullptr, /*delayLoad=*/true);
    if (grid->getGridClass() == openvdb::GRID_LEVEL_SET || !grid->transform().isLinear() ||
        grid->activeVoxelCount() == 0)
      return std::nullopt;  // read whole (a level set becomes a fog volume first)
    VdbTopology t;
    openvdb::CoordBBox extent = grid->evalActiveVoxelBoundingBox();
    extent.expand(1);
    const auto extentMin = grid->getMetadata<openvdb::Vec3IMetadata>("fieldray:extent_min");
    const auto extentMax = grid->getMetadata<openvdb::Vec3IMetadata>("fieldray:extent_max");
    if (extentMin && extentMax)
      extent = openvdb::CoordBBox(openvdb::Coord(extentMin->value()),
                                  openvdb::Coord(extentMax->value()));
    t.extentMin = toVec3d(extent.min());
    t.extentMax = toVec3d(extent.max());
    const openvdb::math::Mat4d m = grid->transform().baseMap()->getAffineMap()->getMat4();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) t.worldFromIndex.linear(r, c) = m(c, r);
    t.worldFromIndex.offset = Vec3d(m(3, 0), m(3, 1), m(3, 2));
    t.voxelSize = grid->voxelSize()[0];
    // Value masks are topology: counting active voxels per leaf reads no leaf values.
    for (auto leaf = grid->tree().cbeginLeaf(); leaf; ++leaf) {
      t.leafCentres.push_back(
          t.worldFromIndex.apply(toVec3d(leaf->origin()) + Vec3d(3.5, 3.5, 3.5)));
      t.leafWeights.push_back(double(leaf->onVoxelCount()));
    }
    for (auto tile = grid->tree().cbeginValueOn(); tile; ++tile)
      if (tile.isTileValue()) {  // active tiles: their voxels, at their centre
        openvdb::CoordBBox b;
        tile.getBoundingBox(b);
        t.leafCentres.push_back(
            t.worldFromIndex.apply(0.5 * (toVec3d(b.min()) + toVec3d(b.max()))));
        t.leafWeights.push_back(double(b.volume()));
      }
    return t;
  });
}

SparseGridField loadSparseField(const FieldDesc& desc, const VdbClip* clip) {
  return vdbErrorsAsInput(desc, [&] {
    PreparedGrid p = prepareGrid(desc, clip);
    openvdb::FloatGrid& grid = *p.grid;
    for (int a = 0; a < 3; ++a)
      if (!BrickSamples::representable(p.extent.min()[a]) ||
          !BrickSamples::representable(p.extent.max()[a]))
        throw InputError(desc.file, desc.path + ".grid",
                         "grid index coordinates beyond ±8388608 are not supported");
    // Active tiles become voxels, so every sampled cell lies in a leaf of the dilated topology:
    // an active tile of an upper node is 2^24 leaves. The bricks are counted before they are made.
    double leaves = double(grid.tree().leafCount());
    auto tile = grid.tree().cbeginValueOn();
    tile.setMaxDepth(openvdb::FloatTree::ValueOnCIter::LEAF_DEPTH - 1);  // tiles, not voxels
    for (; tile; ++tile) leaves += double(tile.getVoxelCount()) / 512;
    checkMemoryBudget(
        leaves * BrickSamples::kValues * sizeof(float),
        "the sparse sampler's bricks for " + std::to_string(std::uint64_t(leaves)) + " leaves",
        desc.file, desc.path + ".file");
    grid.tree().voxelizeActiveTiles();
    openvdb::BoolGrid::Ptr dilated = dilatedTopology(grid);
    dilated->tree().voxelizeActiveTiles();

    std::vector<std::array<int, 3>> leafOrigins;
    leafOrigins.reserve(dilated->tree().leafCount());
    for (auto leaf = dilated->tree().cbeginLeaf(); leaf; ++leaf)
      leafOrigins.push_back({leaf->origin().x(), leaf->origin().y(), leaf->origin().z()});
    BrickSamples bricks(grid.background());
    bricks.allocate(leafOrigins);
    // Fill the bricks in parallel, straight from the leaf buffers: the leaf's own voxels and
    // its apron (the first layer of its +x, +y, +z neighbours), the eight leaves probed once a
    // brick; a voxel outside every leaf (a tile's value, or the background) through a
    // per-thread accessor. The values are the accessor's, only fetched without 217 tree
    // descents a brick (a profile of the sparse cloud's load, issue #30).
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, leafOrigins.size(), 64),
        [&](const tbb::blocked_range<std::size_t>& r) {
          auto accessor = grid.getConstAccessor();
          constexpr int n = BrickSamples::kSide;
          for (std::size_t b = r.begin(); b < r.end(); ++b) {
            const openvdb::Coord o(leafOrigins[b][0], leafOrigins[b][1], leafOrigins[b][2]);
            const openvdb::FloatTree::LeafNodeType* leaves[2][2][2];
            for (int c = 0; c < 8; ++c)
              leaves[c & 1][c >> 1 & 1][c >> 2] =
                  accessor.probeConstLeaf(o.offsetBy(8 * (c & 1), 8 * (c >> 1 & 1), 8 * (c >> 2)));
            float* v = bricks.brick(b);
            for (int k = 0; k < n; ++k)
              for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                  const auto* leaf = leaves[i >> 3][j >> 3][k >> 3];
                  v[(k * n + j) * n + i] =
                      leaf ? leaf->getValue(((i & 7) << 6) | ((j & 7) << 3) | (k & 7))
                           : accessor.getValue(o.offsetBy(i, j, k));
                }
          }
        });
    replaceNonFinite(bricks.data(), bricks.size(), p.lo, p.hi);

    SparseGridField field;
    field.samples = std::move(bricks);
    field.valueRange = p.valueRange;
    field.extentMin = toVec3d(p.extent.min());
    field.extentMax = toVec3d(p.extent.max());
    field.worldFromIndex = p.worldFromIndex;
    field.activeSpans = makeActiveSpans(std::move(dilated), openvdb::Coord(0, 0, 0));
    return field;
  });
}

}  // namespace fieldray::vdb
