// `fieldray convert IN OUT.vdb`: any readable grid input (a .vdb, a NRRD, or a scene .json
// whose field is a grid, e.g. raw) to an OpenVDB float grid; a finite-element mesh (.vtu,
// .msh, unstructured .vtk) is resampled at --voxel-size (mesh_to_vdb.h). Values are stored
// unchanged unless --normalize; voxels within --tolerance of the background (0) become
// inactive and the tree is pruned (grid_to_vdb.h).
// The source's extent is recorded in the grid's metadata, so the converted grid renders
// exactly like its source.
#include <openvdb/openvdb.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.h"
#include "fieldray/io/formats.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/io/vdb/grid_to_vdb.h"
#include "fieldray/io/vdb/mesh_to_vdb.h"
#include "fieldray/io/vdb/vdb_check.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"
#include "fieldray/util/temp_files.h"

namespace fieldray::cli {
namespace {
namespace fs = std::filesystem;

/// The input as a field description, read once: a scene's field, or the file by its
/// extension. A legacy VTK file holding an unstructured grid is a mesh.
FieldDesc inputField(const std::string& input) {
  const std::string ext = lowerExtension(input);
  FieldDesc desc;
  desc.file = input;
  desc.path = "";
  if (ext == ".json") {
    desc = parseScene(readJsonFile(input), input).field;
    if (desc.type == FieldDesc::Type::Charges)
      throw InputError(input, "field.type", "an analytic field has no samples to convert");
  } else if (const auto format = formatOfFile(input)) {
    desc.type = format->fieldType;
  } else {
    throw InputError(input, "",
                     "unsupported input format \"" + ext + "\" (use " + knownExtensions() +
                         " or a scene .json)");
  }
  if (desc.type == FieldDesc::Type::Vtk && isVtkUnstructured(desc.file))
    desc.type = FieldDesc::Type::Mesh;
  return desc;
}

/// The raw description when the input holds plain samples — raw, an uncompressed MetaImage —
/// which are streamed without a dense copy.
std::optional<FieldDesc> plainSamples(const FieldDesc& desc) {
  if (desc.type == FieldDesc::Type::Raw) return desc;
  if (desc.type != FieldDesc::Type::Mhd) return std::nullopt;
  const MhdData mhd = readMhdHeader(desc);
  if (mhd.compressed) return std::nullopt;
  return mhd.raw;
}

/// A level set is converted only when asked (--fog): the values change meaning.
void checkLevelSet(const std::string& input, bool fog) {
  if (lowerExtension(input) != ".vdb") return;
  checkVdbFile(input, "");
  try {
    openvdb::io::File file(input);
    file.open(false);
    for (auto it = file.beginName(); it != file.endName(); ++it) {
      const auto meta = file.readGridMetadata(*it);
      if (meta->getGridClass() == openvdb::GRID_LEVEL_SET && !fog)
        throw InputError(
            input, "",
            "grid \"" + *it + "\" is a level set; --fog converts it to a fog volume " +
                "(inside 1, a ramp across the inner half of the narrow band, outside 0)");
      break;  // the first float grid is the one read; the loader checks its type
    }
  } catch (const openvdb::Exception& e) {
    throw InputError(input, "", std::string("cannot read VDB: ") + e.what());
  }
}

ConvertedGrid fromMesh(const FieldDesc& desc, const ConvertOptions& options) {
  if (!(options.voxelSize > 0))
    throw InputError(options.input, "",
                     "a mesh needs --voxel-size H (world units) to be resampled");
  TetMeshField field = loadMeshField(desc);
  field.finalize(Affine());  // the mesh's own world
  Vec3d lo, hi;
  field.nodeBounds(lo, hi);
  const Vec3d cells = (hi - lo) / options.voxelSize;
  if ((cells.x() + 1) * (cells.y() + 1) * (cells.z() + 1) > kMaxGridSamples)
    throw InputError(options.input, "",
                     "--voxel-size " + std::to_string(options.voxelSize) +
                         " would make more than " + std::to_string(std::uint64_t(kMaxGridSamples)) +
                         " voxels");
  ConvertedGrid out;
  out.grid = meshToVdb(field, options.voxelSize);
  if (out.grid->activeVoxelCount() == 0)
    throw InputError(options.input, "",
                     "no voxel centre lies inside the mesh at --voxel-size " +
                         std::to_string(options.voxelSize));
  out.extent = out.grid->evalActiveVoxelBoundingBox();
  const ValueRange range = options.range ? *options.range
                           : desc.range  ? *desc.range
                                         : field.valueRange;
  out.lo = range.lo;
  out.hi = range.hi;
  if (options.normalize) {
    const double inv = out.hi > out.lo ? 1 / (out.hi - out.lo) : 0;
    for (auto it = out.grid->beginValueOn(); it; ++it)
      it.setValue(float(normalizeDensity(*it, out.lo, inv)));
    out.lo = 0;
    out.hi = 1;
  }
  out.denseVoxels = std::size_t(out.extent.volume());
  return out;
}

}  // namespace

int runConvert(const ConvertOptions& options) {
  if (fs::path(options.output).extension() != ".vdb")
    throw InputError(options.output, "", "the output of convert must be a .vdb file");
  std::error_code ec;
  if (fs::exists(options.output) && fs::equivalent(options.input, options.output, ec))
    throw InputError(options.output, "", "output would overwrite the input");
  const fs::path folder = fs::path(options.output).parent_path();
  if (!folder.empty() && !fs::is_directory(folder))
    throw InputError(options.output, "",
                     "output folder \"" + folder.string() + "\" does not exist");

  initializeOpenVdb();
  checkLevelSet(options.input, options.fog);
  VdbConversion conversion;
  conversion.tolerance = float(options.tolerance);
  conversion.normalize = options.normalize;
  conversion.range = options.range;
  ConvertedGrid made;
  const FieldDesc input = inputField(options.input);
  if (input.type == FieldDesc::Type::Mesh) {
    made = fromMesh(input, options);
  } else {
    std::optional<ConvertedGrid> streamed;
    if (const auto raw = plainSamples(input)) streamed = rawToVdb(*raw, conversion);
    if (streamed) {
      made = std::move(*streamed);
    } else {
      GridField field = loadGridField(input);
      if (!conversion.range) conversion.range = input.range;  // a scene's field.range counts
      made = denseToVdb(field, conversion);
    }
    if (options.voxelSize > 0) resampleVdb(made, options.voxelSize, options.input);
  }
  openvdb::FloatGrid::Ptr grid = made.grid;
  grid->setName(options.grid);
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->insertMeta("fieldray:extent_min", openvdb::Vec3IMetadata(made.extent.min().asVec3i()));
  grid->insertMeta("fieldray:extent_max", openvdb::Vec3IMetadata(made.extent.max().asVec3i()));
  grid->insertMeta("fieldray:source",
                   openvdb::StringMetadata(fs::path(options.input).filename().string()));
  grid->insertMeta("fieldray:value_range",
                   openvdb::Vec2DMetadata(openvdb::Vec2d(made.lo, made.hi)));
  if (options.normalize) grid->insertMeta("fieldray:normalized", openvdb::BoolMetadata(true));
  grid->setSaveFloatAsHalf(options.half);

  // Atomic: a temporary file beside the output, renamed into place.
  const fs::path target(outputTarget(options.output));
  const fs::path temp = target.parent_path() /
                        ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  const TemporaryFileGuard guard(temp.string());
  try {
    openvdb::io::File(temp.string()).write({grid});
  } catch (const openvdb::Exception& e) {
    fs::remove(temp, ec);
    throw InputError(options.output, "", std::string("cannot write VDB: ") + e.what());
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw InputError(options.output, "",
                     "cannot move the finished file into place: " + ec.message());
  }
  const double denseBytes = double(made.denseVoxels) * sizeof(float),
               fileBytes = double(fs::file_size(target));
  std::cout << options.output << ": grid \"" << options.grid << "\", " << grid->activeVoxelCount()
            << " active of " << made.denseVoxels << " voxels, memory "
            << grid->memUsage() / 1048576.0 << " MiB, file " << fileBytes / 1048576.0 << " MiB ("
            << denseBytes / fileBytes << "x smaller than dense float32)\n";
  return 0;
}

}  // namespace fieldray::cli
