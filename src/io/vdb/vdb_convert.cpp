// The module's half of `fieldray convert` (cli/cmd_convert.cpp reads the input and renames the
// finished file into place): the grid made from a raw file, a dense field or a tet mesh
// (grid_to_vdb.h, mesh_to_vdb.h), its metadata, and the write. The source's extent is recorded
// in the grid's metadata, so the converted grid renders exactly like its source.
#include <openvdb/openvdb.h>

#include <filesystem>

#include "fieldray/math/normalization.h"
#include "fieldray/util/error.h"
#include "grid_to_vdb.h"
#include "mesh_to_vdb.h"
#include "vdb_impl.h"

namespace fieldray::vdb {
namespace {

VdbConversion conversionOf(const VdbWrite& write) {
  VdbConversion conversion;
  conversion.tolerance = write.tolerance;
  conversion.normalize = write.normalize;
  conversion.range = write.range;
  return conversion;
}

VdbWritten finishAndWrite(ConvertedGrid& made, const VdbWrite& write) {
  openvdb::FloatGrid::Ptr grid = made.grid;
  grid->setName(write.gridName);
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->insertMeta("fieldray:extent_min", openvdb::Vec3IMetadata(made.extent.min().asVec3i()));
  grid->insertMeta("fieldray:extent_max", openvdb::Vec3IMetadata(made.extent.max().asVec3i()));
  grid->insertMeta("fieldray:source", openvdb::StringMetadata(write.sourceName));
  grid->insertMeta("fieldray:value_range",
                   openvdb::Vec2DMetadata(openvdb::Vec2d(made.lo, made.hi)));
  if (write.normalize) grid->insertMeta("fieldray:normalized", openvdb::BoolMetadata(true));
  // The source's frame (a scan's LPS or RAS): the converted grid is seen as its source is.
  if (write.frame != WorldFrame::Unknown)
    grid->insertMeta("fieldray:frame", openvdb::StringMetadata(worldFrameName(write.frame)));
  grid->setSaveFloatAsHalf(write.half);
  try {
    openvdb::io::File(write.file).write({grid});
  } catch (const openvdb::Exception& e) {
    std::error_code ec;
    std::filesystem::remove(write.file, ec);  // no half-written temporary left behind
    throw InputError(write.outputName, "", std::string("cannot write VDB: ") + e.what());
  }
  VdbWritten written;
  written.written = true;
  written.activeVoxels = grid->activeVoxelCount();
  written.denseVoxels = made.denseVoxels;
  written.memoryBytes = double(grid->memUsage());
  return written;
}

/// A grid converted from samples: resampled when asked, then written.
VdbWritten resampleAndWrite(ConvertedGrid& made, const VdbWrite& write) {
  if (write.voxelSize > 0) resampleVdb(made, write.voxelSize, write.inputName);
  return finishAndWrite(made, write);
}

}  // namespace

bool defaultGrid(const std::string& input, std::string& name) {
  initializeOpenVdb();
  checkFile(input, "");
  try {
    openvdb::io::File file(input);
    file.open(false);
    name = defaultGridName(file);
    return !name.empty() && file.readGridMetadata(name)->getGridClass() == openvdb::GRID_LEVEL_SET;
  } catch (const openvdb::Exception& e) {
    throw InputError(input, "", std::string("cannot read VDB: ") + e.what());
  }
}

VdbWritten convertRaw(const FieldDesc& raw, const VdbWrite& write) {
  initializeOpenVdb();
  std::optional<ConvertedGrid> made = rawToVdb(raw, conversionOf(write));
  if (!made) return {};  // non-finite values: the caller takes the dense route
  return resampleAndWrite(*made, write);
}

VdbWritten convertDense(GridField& field, const VdbWrite& write) {
  initializeOpenVdb();
  ConvertedGrid made = denseToVdb(field, conversionOf(write));
  return resampleAndWrite(made, write);
}

VdbWritten convertMesh(const TetMeshField& field, const VdbWrite& write) {
  initializeOpenVdb();
  ConvertedGrid made;
  made.grid = meshToVdb(field, write.voxelSize);
  if (made.grid->activeVoxelCount() == 0)
    throw InputError(
        write.inputName, "",
        "no voxel centre lies inside the mesh at --voxel-size " + std::to_string(write.voxelSize));
  made.extent = made.grid->evalActiveVoxelBoundingBox();
  const ValueRange range = write.range ? *write.range : field.valueRange;
  made.lo = range.lo;
  made.hi = range.hi;
  if (write.normalize) {
    const double inv = made.hi > made.lo ? 1 / (made.hi - made.lo) : 0;
    for (auto it = made.grid->beginValueOn(); it; ++it)
      it.setValue(float(normalizeDensity(*it, made.lo, inv)));
    made.lo = 0;
    made.hi = 1;
  }
  made.denseVoxels = std::size_t(made.extent.volume());
  return finishAndWrite(made, write);
}

void mergeFiles(const std::vector<std::string>& parts, const std::string& output,
                const std::string& outputName, bool half) {
  initializeOpenVdb();
  openvdb::GridPtrVec grids;
  try {
    for (const std::string& part : parts) {
      openvdb::io::File in(part);
      in.open(false);
      const openvdb::GridPtrVecPtr read = in.getGrids();
      // The half-float choice again: a grid read back keeps it as metadata only.
      for (const openvdb::GridBase::Ptr& grid : *read) grid->setSaveFloatAsHalf(half);
      grids.insert(grids.end(), read->begin(), read->end());
    }
    openvdb::io::File(output).write(grids);
  } catch (const openvdb::Exception& e) {
    std::error_code ec;
    std::filesystem::remove(output, ec);
    throw InputError(outputName, "", std::string("cannot write VDB: ") + e.what());
  }
}

}  // namespace fieldray::vdb
