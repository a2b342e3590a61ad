// VDB grids as fields. SparseGridField (the default): the grid's own leaf buffers, read in
// place (leaf_samples.h), memory that of the tree. GridField (`"storage": "dense"`, and
// convert): the grid copied to a dense lattice over its extent. Either way the dilated
// topology drives HDDA empty-space skipping (vdb_active_spans.cpp) and the extent is the
// trilinear field's support, the active box grown by one voxel.
#include <openvdb/tools/ChangeBackground.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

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

void checkIndexRange(const openvdb::GridBase& base, const std::string& file,
                     const std::string& jsonPath) {
  const auto* grid = dynamic_cast<const openvdb::FloatGrid*>(&base);
  if (!grid) return;
  const auto& root = grid->tree().root();
  using Child = openvdb::FloatTree::RootNodeType::ChildNodeType;
  auto inside = [](const openvdb::Coord& origin) {  // a root child's or tile's whole cube
    for (int a = 0; a < 3; ++a)
      if (origin[a] < -kIndexLimit || origin[a] > kIndexLimit - int(Child::DIM)) return false;
    return true;
  };
  bool ok = true;
  for (auto child = root.cbeginChildOn(); child && ok; ++child) ok = inside(child->origin());
  for (auto tile = root.cbeginValueOn(); tile && ok; ++tile) ok = inside(tile.getCoord());
  if (!ok)
    throw InputError(file, jsonPath,
                     "grid \"" + grid->getName() + "\" has nodes beyond index coordinate ±" +
                         std::to_string(kIndexLimit) + ", which fieldray does not read");
}

/// The frame a VDB's world is in: the one `fieldray convert` recorded (fieldray:frame), else
/// z-up for a Blender (Mantaflow) cache, which its grids give away (`flags`, `phi_*`, the
/// `file_base_resolution` metadata Mantaflow writes), else y-up (OpenVDB's and Houdini's).
WorldFrame frameOfVdb(openvdb::io::File& file, const openvdb::GridBase& grid) {
  if (const auto recorded = grid.getMetadata<openvdb::StringMetadata>("fieldray:frame"))
    if (const auto frame = worldFrameNamed(recorded->value())) return *frame;
  for (auto it = file.beginName(); it != file.endName(); ++it) {
    const std::string name = *it;
    if (name == "flags" || name.rfind("phi_", 0) == 0) return WorldFrame::ZUp;
    const openvdb::GridBase::Ptr meta = file.readGridMetadata(*it);
    if ((*meta)["file_base_resolution"]) return WorldFrame::ZUp;
  }
  const openvdb::MetaMap::Ptr fileMeta = file.getMetadata();
  if (fileMeta && (*fileMeta)["file_base_resolution"]) return WorldFrame::ZUp;
  return WorldFrame::Unknown;
}

namespace {

/// The index box of the samples a field spans: the support of the trilinear field, the active
/// voxels' box grown by one voxel on every side, where interpolation reaches the background.
/// A grid written by `fieldray convert` records its source's extent instead (within
/// kIndexLimit, and not empty).
openvdb::CoordBBox fieldExtent(const openvdb::FloatGrid& grid, const FieldDesc& desc) {
  openvdb::CoordBBox extent = grid.evalActiveVoxelBoundingBox();
  extent.expand(1);  // no overflow: the nodes are within kIndexLimit (checkIndexRange)
  const auto extentMin = grid.getMetadata<openvdb::Vec3IMetadata>("fieldray:extent_min");
  const auto extentMax = grid.getMetadata<openvdb::Vec3IMetadata>("fieldray:extent_max");
  if (!extentMin || !extentMax) return extent;
  extent =
      openvdb::CoordBBox(openvdb::Coord(extentMin->value()), openvdb::Coord(extentMax->value()));
  for (int a = 0; a < 3; ++a)
    if (std::abs(std::int64_t(extent.min()[a])) > kIndexLimit ||
        std::abs(std::int64_t(extent.max()[a])) > kIndexLimit)
      throw InputError(
          desc.file, desc.path + ".grid",
          "fieldray:extent metadata beyond index coordinate ±" + std::to_string(kIndexLimit));
  if (extent.empty())
    throw InputError(desc.file, desc.path + ".grid", "fieldray:extent metadata is empty");
  return extent;
}

/// The float grid of desc: whole, or only the voxels in a world box (OpenVDB's clipped read),
/// or its topology alone (masks, tiles, no leaf values: for readTopology). A grid the check
/// laid out is read with its leaves decoded in parallel (vdb_grid_read.cpp); an instance of
/// another grid goes through OpenVDB's serial read, whole.
openvdb::FloatGrid::Ptr readFloatGrid(const FieldDesc& desc, const openvdb::BBoxd* clip = nullptr,
                                      bool topologyOnly = false, WorldFrame* frame = nullptr) {
  initializeOpenVdb();
  const FileLayout layout = checkFile(desc.file, desc.path + ".file");
  try {
    openvdb::io::File file(desc.file);
    file.open(false);
    std::string name = desc.grid;
    if (!name.empty()) {
      if (!file.hasGrid(name)) {
        std::string names;
        for (auto it = file.beginName(); it != file.endName(); ++it)
          names += (names.empty() ? "" : ", ") + *it;
        throw InputError(desc.file, desc.path + ".grid",
                         "no grid named \"" + name + "\" (the file has: " + names + ")");
      }
    } else {
      name = defaultGridName(file);
      if (name.empty())
        throw InputError(desc.file, desc.path + ".file", "the file has no float grid");
    }
    const openvdb::GridBase::Ptr base =
        readCheckedGrid(file, name, layout, desc.path + ".file", clip, topologyOnly);
    if (frame) *frame = frameOfVdb(file, *base);
    file.close();
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid)
      throw InputError(
          desc.file, desc.path + ".grid",
          "grid \"" + base->getName() + "\" holds " + base->valueType() + ", not float");
    checkIndexRange(*grid, desc.file, desc.path + ".grid");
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

/// The finite min and max of some active values, and whether any was not finite.
struct ValueSpan {
  double lo = INFINITY, hi = -INFINITY;
  bool nonFinite = false;
  void add(float v) {
    if (!std::isfinite(v)) {
      nonFinite = true;
      return;
    }
    lo = std::min(lo, double(v));
    hi = std::max(hi, double(v));
  }
  void add(const ValueSpan& o) {
    lo = std::min(lo, o.lo);
    hi = std::max(hi, o.hi);
    nonFinite |= o.nonFinite;
  }
};

/// The tiles above the leaves: active ones count; inactive ones take the background, unless
/// `readsLeavesOnly` (the sparse sampler reads the background off the leaves, and visiting the
/// millions of inactive tiles of a sparse tree's nodes costs more than the rest).
ValueSpan prepareTiles(openvdb::FloatTree& tree, float background, bool readsLeavesOnly) {
  ValueSpan span;
  if (readsLeavesOnly) {
    auto tile = tree.beginValueOn();
    tile.setMaxDepth(openvdb::FloatTree::ValueOnIter::LEAF_DEPTH - 1);  // tiles, not voxels
    for (; tile; ++tile) span.add(*tile);
    return span;
  }
  auto tile = tree.beginValueAll();
  tile.setMaxDepth(openvdb::FloatTree::ValueAllIter::LEAF_DEPTH - 1);
  for (; tile; ++tile) {
    if (tile.isValueOn())
      span.add(*tile);
    else
      tile.setValue(background);
  }
  return span;
}

/// Every leaf's inactive voxels set to the background, its active ones counted, in parallel.
ValueSpan prepareLeaves(openvdb::FloatTree& tree, float background) {
  std::vector<openvdb::FloatTree::LeafNodeType*> leaves;
  leaves.reserve(tree.leafCount());
  tree.getNodes(leaves);
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, leaves.size(), 16), ValueSpan(),
      [&](const tbb::blocked_range<std::size_t>& r, ValueSpan span) {
        for (std::size_t l = r.begin(); l < r.end(); ++l) {
          float* values = leaves[l]->buffer().data();
          const auto& active = leaves[l]->getValueMask();
          for (openvdb::Index n = 0; n < openvdb::FloatTree::LeafNodeType::SIZE; ++n) {
            if (active.isOn(n))
              span.add(values[n]);
            else
              values[n] = background;
          }
        }
        return span;
      },
      [](ValueSpan a, const ValueSpan& b) {
        a.add(b);
        return a;
      });
}

/// Non-finite active values become the finite max (+inf) or min (−inf, NaN), as every
/// format's are (field_loaders.h).
/// Returns how many there were; with lo > hi (none finite: a slab) they are only counted.
std::uint64_t replaceNonFinite(openvdb::FloatTree& tree, double lo, double hi) {
  std::uint64_t count = 0;
  for (auto it = tree.beginValueOn(); it; ++it)
    if (!std::isfinite(*it)) {
      ++count;
      if (lo <= hi) it.setValue(*it > 0 ? float(hi) : float(lo));  // NaN fails "> 0"
    }
  return count;
}

/// Every value |v|, the background's too; returns the active values' new finite range.
ValueSpan takeMagnitude(openvdb::FloatGrid& grid) {
  ValueSpan span;
  for (auto it = grid.tree().beginValueOn(); it; ++it) {
    it.setValue(std::abs(*it));
    span.add(*it);
  }
  openvdb::tools::changeBackground(grid.tree(), std::abs(grid.background()));
  return span;
}

/// A grid read and made ready for either sampler: level sets as fog, inactive values the
/// background, non-finite values replaced, the extent (its support, or the source's recorded
/// one), the finite range.
struct PreparedGrid {
  openvdb::FloatGrid::Ptr grid;
  openvdb::CoordBBox extent;  ///< index box of the samples the field spans
  double lo, hi;              ///< finite min and max of the active values
  ValueRange valueRange;      ///< the default normalisation
  Affine worldFromIndex;      ///< of the VDB index space
  FieldInfo info;             ///< frame, name, magnitude, non-finite count
};

PreparedGrid prepareGrid(const FieldDesc& desc, bool sparse, const VdbClip* clip = nullptr) {
  PreparedGrid p;
  openvdb::BBoxd box;
  if (clip)
    box =
        openvdb::BBoxd(openvdb::Vec3d(clip->worldMin.x(), clip->worldMin.y(), clip->worldMin.z()),
                       openvdb::Vec3d(clip->worldMax.x(), clip->worldMax.y(), clip->worldMax.z()));
  p.grid = readFloatGrid(desc, clip ? &box : nullptr, false, &p.info.frame);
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
  if (!std::isfinite(background))
    throw InputError(desc.file, desc.path + ".grid",
                     "grid \"" + grid.getName() + "\" has a non-finite background value");
  const ValueSpan tiles = prepareTiles(grid.tree(), background, sparse);
  const ValueSpan leaves = prepareLeaves(grid.tree(), background);
  p.lo = std::min(tiles.lo, leaves.lo);
  p.hi = std::max(tiles.hi, leaves.hi);
  if (!(p.lo <= p.hi) && !clip && !desc.slab)
    throw InputError(desc.file, desc.path + ".grid", "grid has no finite active value");
  if (tiles.nonFinite || leaves.nonFinite) {
    const ValueRange as = desc.nonFiniteAs ? *desc.nonFiniteAs : ValueRange{p.lo, p.hi};
    p.info.nonFinite = replaceNonFinite(grid.tree(), as.lo, as.hi);
  }
  p.info.name = fieldInfoFromName(grid.getName()).name;
  p.info.finiteLo = p.lo, p.info.finiteHi = p.hi;
  const bool magnitude = magnitudeOf(desc, p.lo, p.hi, p.info);
  if (magnitude) {
    const ValueSpan span = takeMagnitude(grid);
    p.lo = span.lo, p.hi = span.hi;
    markMagnitude(p.info);
  }

  p.extent = fieldExtent(grid, desc);

  // A grid from `fieldray convert` records its source's range: the default normalisation then
  // matches the source's (whose inactive zeros count towards its min).
  p.valueRange = {p.lo, p.hi};
  if (const auto recorded = grid.getMetadata<openvdb::Vec2DMetadata>("fieldray:value_range")) {
    if (recorded->value()[1] > recorded->value()[0] && !magnitude)  // of the raw values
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
    PreparedGrid p = prepareGrid(desc, /*sparse=*/false);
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
    field.valueRange = p.valueRange;
    field.extentMax = Vec3d(size.x() - 1, size.y() - 1, size.z() - 1);
    // Local index 0 is the extent's minimum.
    field.worldFromIndex =
        p.worldFromIndex.after(Affine::scaleTranslate(Vec3d(1, 1, 1), toVec3d(extent.min())));
    field.activeSpans = makeActiveSpans(grid, extent.min());
    field.info = p.info;
    return field;
  });
}

std::optional<VdbTopology> readTopology(const FieldDesc& desc) {
  return vdbErrorsAsInput(desc, [&]() -> std::optional<VdbTopology> {
    const openvdb::FloatGrid::Ptr grid = readFloatGrid(desc, nullptr, /*topologyOnly=*/true);
    if (grid->getGridClass() == openvdb::GRID_LEVEL_SET || !grid->transform().isLinear() ||
        grid->activeVoxelCount() == 0)
      return std::nullopt;  // read whole (a level set becomes a fog volume first)
    VdbTopology t;
    const openvdb::CoordBBox extent = fieldExtent(*grid, desc);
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
    auto tile = grid->tree().cbeginValueOn();
    tile.setMaxDepth(openvdb::FloatTree::ValueOnCIter::LEAF_DEPTH - 1);  // tiles, not voxels
    for (; tile; ++tile) {  // active tiles: their voxels, at their centre
      openvdb::CoordBBox b;
      tile.getBoundingBox(b);
      t.leafCentres.push_back(t.worldFromIndex.apply(0.5 * (toVec3d(b.min()) + toVec3d(b.max()))));
      t.leafWeights.push_back(double(b.volume()));
    }
    return t;
  });
}

SparseGridField loadSparseField(const FieldDesc& desc, const VdbClip* clip) {
  return vdbErrorsAsInput(desc, [&] {
    PreparedGrid p = prepareGrid(desc, /*sparse=*/true, clip);
    openvdb::FloatGrid& grid = *p.grid;
    for (int a = 0; a < 3; ++a)
      if (!LeafSamples::representable(p.extent.min()[a]) ||
          !LeafSamples::representable(p.extent.max()[a]))
        throw InputError(desc.file, desc.path + ".grid",
                         "grid index coordinates beyond ±8388608 are not supported");
    // Active tiles become leaves, so every value off the leaves is the background: an active
    // tile of an upper node is 2^24 leaves. They are counted before they are made.
    using Leaf = openvdb::FloatTree::LeafNodeType;
    double tileLeaves = 0;
    auto tile = grid.tree().cbeginValueOn();
    tile.setMaxDepth(openvdb::FloatTree::ValueOnCIter::LEAF_DEPTH - 1);  // tiles, not voxels
    for (; tile; ++tile) tileLeaves += double(tile.getVoxelCount()) / Leaf::SIZE;
    checkMemoryBudget(
        tileLeaves * (sizeof(Leaf) + Leaf::SIZE * sizeof(float)),
        "the leaves of the grid's active tiles (" + std::to_string(std::uint64_t(tileLeaves)) + ")",
        desc.file, desc.path + ".file");
    grid.tree().voxelizeActiveTiles();
    LeafSamples samples(grid.background(), p.grid, 0);
    samples.reserve(grid.tree().leafCount());
    for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf)
      samples.addLeaf(leaf->origin().x(), leaf->origin().y(), leaf->origin().z(),
                      leaf->buffer().data());
    // Then the leaves the one-voxel dilation reaches join the tree, as masks without values,
    // outside the sampler's table: the span walk steps through the tree itself (a separate
    // dilated tree was 22 MB of the sparse cloud's peak), and the sampler reads the background
    // there as it would where there is no leaf.
    addDilatedLeaves(grid.tree());
    samples.setOwnerBytes(grid.memUsage());
    SparseGridField field;
    field.samples = std::move(samples);
    field.valueRange = p.valueRange;
    field.extentMin = toVec3d(p.extent.min());
    field.extentMax = toVec3d(p.extent.max());
    field.worldFromIndex = p.worldFromIndex;
    field.activeSpans = makeLeafActiveSpans(p.grid);
    field.info = p.info;
    return field;
  });
}

}  // namespace fieldray::vdb
