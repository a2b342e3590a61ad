// VDB grids as GridField: the grid is copied to a dense lattice over its extent (the box of
// its active voxel centres, plus one voxel of padding so every lattice cell is complete), and
// its dilated active topology drives HDDA empty-space skipping (active_spans.cpp).
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/LevelSetUtil.h>

#include <cmath>

#include "field/active_spans_vdb.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"

namespace fieldray {
namespace {

openvdb::FloatGrid::Ptr readFloatGrid(const FieldDesc& desc) {
  openvdb::initialize();
  try {
    openvdb::io::File file(desc.file);
    file.open(/*delayLoad=*/false);
    openvdb::GridBase::Ptr base;
    if (!desc.grid.empty()) {
      if (!file.hasGrid(desc.grid)) {
        std::string names;
        for (auto it = file.beginName(); it != file.endName(); ++it)
          names += (names.empty() ? "" : ", ") + *it;
        throw InputError(desc.file, desc.path + ".grid",
                         "no grid named \"" + desc.grid + "\" (the file has: " + names + ")");
      }
      base = file.readGrid(desc.grid);
    } else {
      for (auto it = file.beginName(); it != file.endName() && !base; ++it) {
        auto g = file.readGrid(*it);
        if (g->isType<openvdb::FloatGrid>()) base = g;
      }
      if (!base) throw InputError(desc.file, desc.path + ".file", "the file has no float grid");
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

}  // namespace

GridField loadVdbField(const FieldDesc& desc) {
  openvdb::FloatGrid::Ptr grid = readFloatGrid(desc);
  if (!grid->transform().isLinear())
    throw InputError(desc.file, desc.path + ".grid", "grid has a non-linear (frustum) transform");
  if (grid->getGridClass() == openvdb::GRID_LEVEL_SET) {
    // Level set → fog volume: inside = 1, outside = 0, a linear ramp across the interior
    // half of the narrow band (OpenVDB's sdfToFogVolume); the exterior becomes inactive.
    openvdb::tools::sdfToFogVolume(*grid);
  }
  if (grid->activeVoxelCount() == 0)
    throw InputError(desc.file, desc.path + ".grid",
                     "grid \"" + grid->getName() + "\" has no active voxels");

  // docs/design.md §2: values at inactive voxels are the background.
  const float background = grid->background();
  for (auto it = grid->tree().beginValueOff(); it; ++it) it.setValue(background);

  // A grid written by `fieldray convert` records its source's extent; else the active voxels'.
  openvdb::CoordBBox extent = grid->evalActiveVoxelBoundingBox();
  const auto extentMin = grid->getMetadata<openvdb::Vec3IMetadata>("fieldray:extent_min");
  const auto extentMax = grid->getMetadata<openvdb::Vec3IMetadata>("fieldray:extent_max");
  if (extentMin && extentMax) {
    extent =
        openvdb::CoordBBox(openvdb::Coord(extentMin->value()), openvdb::Coord(extentMax->value()));
    if (extent.empty())
      throw InputError(desc.file, desc.path + ".grid", "fieldray:extent metadata is empty");
  }
  const openvdb::Coord size = extent.dim();  // voxel centres per axis
  const double count = double(size.x() + 1) * (size.y() + 1) * (size.z() + 1);
  if (count > kMaxGridSamples)
    throw InputError(
        desc.file, desc.path + ".grid",
        "active extent of " + std::to_string(count) + " voxels is too large for the dense sampler");

  GridField field;
  field.samples = DenseSamples(size.x() + 1, size.y() + 1, size.z() + 1, background);
  const openvdb::CoordBBox padded(extent.min(), extent.max().offsetBy(1));
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(padded, field.samples.data());
  openvdb::tools::copyToDense(*grid, dense);

  double lo = INFINITY, hi = -INFINITY;
  for (auto it = grid->tree().cbeginValueOn(); it; ++it) {
    const float v = *it;
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, double(v));
    hi = std::max(hi, double(v));
  }
  if (!(lo <= hi))
    throw InputError(desc.file, desc.path + ".grid", "grid has no finite active value");
  replaceNonFinite(field.samples.data(), field.samples.size(), lo, hi);
  // A grid from `fieldray convert` records its source's range: the default normalisation then
  // matches the source's (whose inactive zeros count towards its min).
  double rangeLo = lo, rangeHi = hi;
  if (const auto recorded = grid->getMetadata<openvdb::Vec2DMetadata>("fieldray:value_range")) {
    if (recorded->value()[1] > recorded->value()[0]) {
      rangeLo = recorded->value()[0];
      rangeHi = recorded->value()[1];
    }
  }
  field.valueRange = {rangeLo, rangeHi};
  field.extentMax = Vec3d(size.x() - 1, size.y() - 1, size.z() - 1);

  // worldFromIndex of the grid, then shifted so local index 0 is the extent's minimum.
  const openvdb::math::Mat4d m = grid->transform().baseMap()->getAffineMap()->getMat4();
  Affine worldFromVdbIndex;  // OpenVDB's Mat4 acts on row vectors: world = index · M
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) worldFromVdbIndex.linear(r, c) = m(c, r);
  worldFromVdbIndex.offset = Vec3d(m(3, 0), m(3, 1), m(3, 2));
  const Vec3d origin(extent.min().x(), extent.min().y(), extent.min().z());
  field.worldFromIndex = worldFromVdbIndex.after(Affine::scaleTranslate(Vec3d(1, 1, 1), origin));
  field.activeSpans = makeActiveSpans(*grid, extent.min());
  return field;
}

}  // namespace fieldray
