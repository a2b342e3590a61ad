// The VDB module's interface (docs/design.md §6, "Start-up"). Everything that calls into
// libopenvdb — the structure check (vdb_check.h), the VDB field loaders (field_loaders.h), the
// HDDA span walker (active_spans.h), `convert` and `info` of a .vdb — lives in a separate
// shared object, `libfieldray_vdb.so`, opened with dlopen the first time a VDB is touched.
// Debian's libopenvdb has ~69k symbol relocations, bound at load: linked into the binary it
// cost every process (`--version`, `info`, a charges render) ~50 ms before `main`.
//
// What crosses: fieldray's own plain types (FieldDesc, GridField, SparseGridField, TetMeshField,
// VdbTopology) and ActiveSpans objects, whose code stays in the module, which is never closed;
// so the module accepts only the core of its own build (util/plugin_module.h). It links its own
// copy of the core code it uses, hidden. Its calls below never throw: each returns a
// ModuleStatus (util/module_status.h), which the core turns back into its own errors. Only the
// span walker's calls (ActiveSpans, one per ray interval) are direct, and they can throw only
// std::bad_alloc.
#pragma once

#include <optional>
#include <string>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/module_status.h"

namespace fieldray {

/// `fieldray convert`'s output grid (grid_to_vdb.h, mesh_to_vdb.h): values unchanged unless
/// `normalize`; voxels within `tolerance` of the background 0 inactive; resampled to axis-aligned
/// voxels of `voxelSize` when > 0 (meshes always are). The source's extent, file name and value
/// range are recorded in the grid's metadata.
struct VdbWrite {
  std::string file;        ///< written here (the caller's temporary; it renames)
  std::string inputName;   ///< the input as the user named it (errors)
  std::string outputName;  ///< the output as the user named it (errors)
  std::string sourceName;  ///< recorded as fieldray:source
  std::string gridName = "density";
  float tolerance = 0;
  bool normalize = false, half = false;
  double voxelSize = 0;
  std::optional<ValueRange> range;  ///< for normalize and the recorded range; default the data's
  WorldFrame frame = WorldFrame::Unknown;  ///< the source's, recorded as fieldray:frame
};

/// What was written, for convert's report line.
struct VdbWritten {
  bool written = false;  ///< convertRaw: false when the raw file holds non-finite values
  std::uint64_t activeVoxels = 0, denseVoxels = 0;
  double memoryBytes = 0;  ///< the grid's tree in memory
};

class VdbModule {
 public:
  virtual ~VdbModule() = default;

  /// checkVdbFile (vdb_check.h).
  virtual ModuleStatus check(const std::string& file, const std::string& jsonPath) const = 0;
  /// loadVdbField, loadSparseVdbField and readVdbTopology (field_loaders.h).
  virtual ModuleStatus loadDense(const FieldDesc& desc, GridField& out) const = 0;
  virtual ModuleStatus loadSparse(const FieldDesc& desc, const VdbClip* clip,
                                  SparseGridField& out) const = 0;
  virtual ModuleStatus readTopology(const FieldDesc& desc,
                                    std::optional<VdbTopology>& out) const = 0;

  /// `fieldray info FILE.vdb`: every grid with its type, class, voxel size, index bbox, active
  /// voxels, value range and memory. `text` holds what was found before any failure.
  virtual ModuleStatus describe(const std::string& file, std::string& text) const = 0;

  /// The name of the grid a scene without field.grid reads (density, else the first non-empty
  /// float grid) and whether it is a level set: convert refuses one without --fog, and a quick
  /// look shows its surface.
  virtual ModuleStatus defaultGrid(const std::string& file, std::string& name,
                                   bool& levelSet) const = 0;
  /// convert from a raw or plain MetaImage description, streamed in slabs with no dense copy;
  /// `out.written` false (and nothing written) when it holds non-finite values.
  virtual ModuleStatus convertRaw(const FieldDesc& raw, const VdbWrite& write,
                                  VdbWritten& out) const = 0;
  /// convert from a dense field (normalised in place when asked).
  virtual ModuleStatus convertDense(GridField& field, const VdbWrite& write,
                                    VdbWritten& out) const = 0;
  /// convert from a tet-mesh field finalized in its own world, at write.voxelSize.
  virtual ModuleStatus convertMesh(const TetMeshField& field, const VdbWrite& write,
                                   VdbWritten& out) const = 0;
  /// convert with attributes: the grids of `parts` (files convert wrote, one grid each), in
  /// order, written together into `file`; `outputName` names the output in errors.
  virtual ModuleStatus mergeFiles(const std::vector<std::string>& parts, const std::string& file,
                                  const std::string& outputName, bool half) const = 0;
};

/// The module's entry point, `extern "C" const VdbModule* fieldray_vdb_module(const char*
/// buildToken)`: the module when the token is its own build's, else null.
inline constexpr const char* kVdbModuleEntry = "fieldray_vdb_module";
inline constexpr const char* kVdbModuleFile = "libfieldray_vdb.so";

/// The module, loaded on first use (thread-safe; plugin_module.h says where it looks).
const VdbModule& vdbModule();

}  // namespace fieldray
