// `fieldray info FILE.vdb` (VdbModule::describe): every grid with its type, class, voxel size,
// index bbox, active voxels, value range, memory, and what `render` would allocate for it.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Count.h>

#include <sstream>

#include "fieldray/util/error.h"
#include "vdb_impl.h"

namespace fieldray::vdb {

void describeFile(const std::string& path, std::string& text) {
  initializeOpenVdb();
  const FileLayout layout = checkFile(path, "");
  std::ostringstream out;
  // What was found so far stays in `text` when a later grid fails (the caller prints it).
  struct Flush {
    std::ostringstream& out;
    std::string& text;
    ~Flush() { text = out.str(); }
  } flush{out, text};
  try {
    openvdb::io::File file(path);
    file.open(false);
    out << path << ": OpenVDB file, version " << file.version() << "\n";
    int floatGrids = 0;
    for (auto it = file.beginName(); it != file.endName(); ++it)
      floatGrids += file.readGridMetadata(*it)->isType<openvdb::FloatGrid>();
    if (floatGrids > 1)
      out << "  attributes    each float grid can be the field (field.grid) or an attribute "
             "beside it: \"attributes\": {\"NAME\": {\"grid\": \"GRID\"}}\n";
    bool framed = false;
    for (auto it = file.beginName(); it != file.endName(); ++it) {
      // Only float grids were checked to the last byte (vdb_check.h), and only they render;
      // the others are listed from their headers.
      const openvdb::GridBase::Ptr header = file.readGridMetadata(*it);
      // Names go to a terminal: control characters (a newline in a name) are escaped.
      std::string name;
      for (char c : header->getName())
        name += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? '?' : c;
      if (!framed) {
        out << "  frame         " << worldFrameName(frameOfVdb(file, *header))
            << " (the default views' up; field.frame sets it)\n";
        framed = true;
      }
      if (!header->isType<openvdb::FloatGrid>()) {
        const auto count = header->getMetadata<openvdb::Int64Metadata>("file_voxel_count");
        out << "grid \"" << name << "\"\n"
            << "  type          " << header->valueType() << " (not read: fieldray renders "
            << "float grids)\n"
            << "  class         " << openvdb::GridBase::gridClassToString(header->getGridClass())
            << "\n";
        if (count)
          out << "  active voxels " << count->value() << (count->value() == 0 ? " (empty)" : "")
              << "\n";
        continue;
      }
      const openvdb::GridBase::Ptr grid = readCheckedGrid(file, *it, layout, "", nullptr, false);
      checkIndexRange(*grid, path, "");  // the box and its dims below must not overflow
      const openvdb::Vec3d voxel = grid->voxelSize();
      out << "grid \"" << name << "\"\n"
          << "  type          " << grid->valueType() << "\n"
          << "  class         " << openvdb::GridBase::gridClassToString(grid->getGridClass())
          << "\n"
          << "  voxel size    " << voxel.x() << " " << voxel.y() << " " << voxel.z() << "\n"
          << "  map           " << grid->transform().mapType() << ", index (0,0,0) at world "
          << grid->transform().indexToWorld(openvdb::Vec3d(0, 0, 0)) << "\n";
      if (grid->activeVoxelCount() == 0) {
        // An empty grid's box is the inverted ±2147483647 of OpenVDB: not worth printing.
        out << "  active voxels 0 (empty)\n";
        continue;
      }
      const openvdb::CoordBBox bbox = grid->evalActiveVoxelBoundingBox();
      out << "  index bbox    " << bbox.min() << " - " << bbox.max() << "\n"
          << "  dims          " << bbox.dim().x() << " x " << bbox.dim().y() << " x "
          << bbox.dim().z() << "\n"
          << "  active voxels " << grid->activeVoxelCount() << "\n"
          << "  leaves        " << grid->baseTree().leafCount() << "\n"
          << "  memory        " << grid->memUsage() / (1024.0 * 1024.0) << " MiB (tree)\n";
      if (auto floats = openvdb::gridPtrCast<openvdb::FloatGrid>(grid)) {
        if (grid->getGridClass() == openvdb::GRID_LEVEL_SET) {
          const auto mm = openvdb::tools::minMax(floats->tree());
          out << "  value range   " << mm.min() << " " << mm.max() << " (signed distance)\n"
              << "  renders as    a fog volume: 1 inside, 0 outside, a ramp across the inner "
                 "half of the band\n";
        } else {
          const auto mm = openvdb::tools::minMax(floats->tree());
          out << "  value range   " << mm.min() << " " << mm.max() << "\n"
              << "  background    " << floats->background() << "\n";
          // What `render` holds for it: the tree, its leaves read in place, and the dilated
          // topology the span walk steps through.
          FieldDesc desc;
          desc.file = path;
          desc.grid = grid->getName();
          const SparseGridField field = loadSparseField(desc, nullptr);
          out << "  render memory " << field.samples.bytes() / (1024.0 * 1024.0) << " MiB ("
              << field.samples.leafCount() << " leaves of 8^3 voxels, sparse)\n";
        }
      }
    }
    file.close();
  } catch (const openvdb::Exception& e) {
    throw InputError(path, "", std::string("cannot read VDB: ") + e.what());
  }
}

}  // namespace fieldray::vdb
