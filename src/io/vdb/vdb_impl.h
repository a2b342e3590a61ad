// Private to the VDB module (vdb_module.h): the functions its entry points call. They throw
// InputError like the rest of fieldray; vdb_module.cpp turns that into a ModuleStatus.
#pragma once

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fieldray/io/vdb/vdb_module.h"

namespace fieldray::vdb {

/// openvdb::initialize(), without OpenVDB's delayed-load metadata type: its reader trusts its
/// counts, and fieldray reads files whole or clipped, never delayed, so "__delayedload" items
/// are read as unknown bytes (bounded by the check) and skipped. Idempotent and thread-safe.
void initializeOpenVdb();

/// Where a float grid's tree lies in its file, as the structure check walked it: what
/// readCheckedGrid needs to read the leaves' buffers in parallel (vdb_grid_read.cpp).
struct FloatGridLayout {
  std::uint32_t compression = 0;  ///< the grid's io::COMPRESS_* flags
  bool half = false;              ///< values stored as 16-bit floats
  std::int64_t topologyPos = 0;   ///< where Tree::readTopology starts
  /// Each leaf's buffer (its value mask, then its values), in the order Tree::readBuffers
  /// and a leaf iterator visit the leaves; the last one ends at endPos.
  std::vector<std::int64_t> leafPos;
  std::int64_t endPos = 0;
};

/// The header fields every stream over the file is tagged with, and each float grid's layout
/// by the name File::beginName gives it (not instances: they share their parent's tree).
struct FileLayout {
  std::uint32_t fileVersion = 0, libraryMajor = 0, libraryMinor = 0;
  std::map<std::string, FloatGridLayout> floatGrids;
};

/// checkVdbFile (vdb_check.h); it returns what it found of the file's layout.
FileLayout checkFile(const std::string& file, const std::string& jsonPath);

/// Grid `name` of an open, checked file as File::readGrid reads it (or clipped to a world box
/// as readGrid(name, box) does; or, with topologyOnly, a float grid's topology alone: leaves
/// with masks and no values). A float grid the check laid out has its leaves decoded in
/// parallel (vdb_grid_read.cpp); any other grid, an instance included, is OpenVDB's read,
/// whole or clipped. Throws InputError at jsonPath where the file does not read as the layout
/// says.
openvdb::GridBase::Ptr readCheckedGrid(openvdb::io::File& file, const std::string& name,
                                       const FileLayout& layout, const std::string& jsonPath,
                                       const openvdb::BBoxd* worldClip, bool topologyOnly);

/// Index coordinates fieldray reads: every node of a tree, and a recorded extent, lie within
/// [−2^23, 2^23). Beyond it the coordinate arithmetic of the walk and the samplers (the
/// dilation's neighbour leaves, the walk box's end, the sampler's leaf keys, an extent's size)
/// could overflow 32 bits; 2^23 voxels of 1 mm are 8 km, and LeafSamples packs 24 bits.
constexpr int kIndexLimit = 1 << 23;

/// Refuses (InputError at jsonPath) a float grid with a node outside kIndexLimit: a leaf
/// need hold no active voxel to be walked and sampled, so the root's children and active
/// tiles are checked, not the active box. A grid of another type passes.
void checkIndexRange(const openvdb::GridBase& grid, const std::string& file,
                     const std::string& jsonPath);

/// The grid a field without `grid` reads from an open file (vdb_field.cpp): "density" when
/// the file has a float grid of that name, else the first float grid with active voxels, else
/// the first float grid; "" when there is none.
std::string defaultGridName(openvdb::io::File& file);
/// The frame of the file's world (docs/design.md §2): fieldray:frame, Mantaflow's z-up, y-up.
WorldFrame frameOfVdb(openvdb::io::File& file, const openvdb::GridBase& grid);

/// loadVdbField, loadSparseVdbField, readVdbTopology (field_loaders.h).
GridField loadDenseField(const FieldDesc& desc);
SparseGridField loadSparseField(const FieldDesc& desc, const VdbClip* clip);
std::optional<VdbTopology> readTopology(const FieldDesc& desc);

/// VdbModule::describe.
void describeFile(const std::string& file, std::string& text);

/// VdbModule::defaultGrid, convertRaw, convertDense, convertMesh (vdb_convert.cpp): the
/// default grid's name, and whether it is a level set.
bool defaultGrid(const std::string& file, std::string& name);
VdbWritten convertRaw(const FieldDesc& raw, const VdbWrite& write);
VdbWritten convertDense(GridField& field, const VdbWrite& write);
VdbWritten convertMesh(const TetMeshField& field, const VdbWrite& write);
/// VdbModule::mergeFiles (vdb_convert.cpp).
void mergeFiles(const std::vector<std::string>& parts, const std::string& output,
                const std::string& outputName, bool half);

}  // namespace fieldray::vdb
