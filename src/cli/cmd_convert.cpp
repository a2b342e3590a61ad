// `fieldray convert IN OUT.vdb`: any readable grid input (a .vdb, a NRRD, or a scene .json
// whose field is a grid, e.g. raw) to an OpenVDB float grid; a finite-element mesh (.vtu,
// .msh, unstructured .vtk) is resampled at --voxel-size (src/io/vdb/mesh_to_vdb.h). Values are
// stored unchanged unless --normalize; voxels within --tolerance of the background (0) become
// inactive and the tree is pruned (src/io/vdb/grid_to_vdb.h).
// The source's extent is recorded in the grid's metadata, so the converted grid renders
// exactly like its source. This file reads the input and places the output; the grid itself is
// made and written by the VDB module (vdb_module.h).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "fieldray/color/colorize.h"
#include "fieldray/io/formats.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/io/mesh/tet_mesh_files.h"
#include "fieldray/io/vdb/vdb_module.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"
#include "fieldray/util/temp_files.h"

namespace fieldray::cli {
namespace {
namespace fs = std::filesystem;

/// The input as a field description, read once: a scene's field (and its attributes), or the
/// file by its extension. A legacy VTK file holding an unstructured grid is a mesh.
FieldDesc inputField(const std::string& input, std::vector<AttributeDesc>* attributes) {
  const std::string ext = lowerExtension(input);
  FieldDesc desc;
  desc.file = input;
  desc.path = "";
  if (ext == ".json") {
    const SceneDesc scene = parseScene(readJsonFile(input), input);
    desc = scene.field;
    *attributes = scene.attributes;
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

/// The raw description when the input holds plain samples — raw, an uncompressed MetaImage
/// whose axes are the world's — which are streamed without a dense copy.
std::optional<FieldDesc> plainSamples(const FieldDesc& desc) {
  if (desc.type == FieldDesc::Type::Raw) return desc;
  if (desc.type != FieldDesc::Type::Mhd) return std::nullopt;
  const MhdData mhd = readMhdHeader(desc);
  if (mhd.compressed || !mhd.axisAligned) return std::nullopt;
  return mhd.raw;
}

/// A finite-element mesh resampled at --voxel-size, its range resolved (the command line's,
/// the scene's, the data's).
VdbWritten fromMesh(const FieldDesc& desc, const ConvertOptions& options, VdbWrite& write) {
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
                     "--voxel-size " + numberText(options.voxelSize) + " would make more than " +
                         std::to_string(std::uint64_t(kMaxGridSamples)) + " voxels");
  write.range = options.range ? *options.range : desc.range ? *desc.range : field.valueRange;
  VdbWritten written;
  throwIfFailed(vdbModule().convertMesh(field, write, written));
  return written;
}

/// `worldFromIndex` with each index axis's step set to `spacing` (its direction and the
/// origin kept).
Affine withSpacing(Affine worldFromIndex, const Vec3d& spacing) {
  for (int a = 0; a < 3; ++a) {
    Vec3d axis(0, 0, 0);
    axis[a] = 1;
    const double length = worldFromIndex.applyLinear(axis).length();
    for (int r = 0; r < 3; ++r) worldFromIndex.linear(r, a) *= spacing[a] / length;
  }
  return worldFromIndex;
}

/// A map OpenVDB can hold and fieldray render: OpenVDB refuses a determinant below 3·10⁻¹⁵
/// ("nearly singular", its Maps.h), i.e. voxels under ~1.4·10⁻⁵ a side, and voxels beyond
/// 10¹⁰⁰ make an extent render cannot fit. Checked before the module is asked to write.
void checkVdbMap(const Affine& worldFromIndex, const std::string& input) {
  const double det = std::abs(worldFromIndex.linear.det());
  double longest = 0;
  for (int a = 0; a < 3; ++a)
    longest = std::max(longest, Vec3d(worldFromIndex.linear(0, a), worldFromIndex.linear(1, a),
                                      worldFromIndex.linear(2, a))
                                    .length());
  if (!(det >= 3e-15))
    throw InputError(input, "--spacing",
                     "voxels this small (a voxel's volume " + numberText(det) +
                         ") are below what OpenVDB's transforms hold (3e-15): give the spacing "
                         "in larger units (mm rather than m)");
  if (!(longest <= 1e100) || !std::isfinite(worldFromIndex.offset.length()))
    throw InputError(input, "--spacing",
                     "a voxel spacing of " + numberText(longest) +
                         " is beyond what can be rendered (at most 1e100)");
}

/// A grid input: streamed when it holds plain samples, else loaded whole.
VdbWritten fromGrid(FieldDesc input, const std::optional<Vec3d>& spacing, VdbWrite& write) {
  VdbWritten written;
  if (spacing && input.type == FieldDesc::Type::Segy) {
    input.spacing = *spacing;  // instead of the headers'
    input.spacingGiven = true;
  }
  if (auto raw = plainSamples(input)) {
    if (spacing) raw->spacing = *spacing;
    checkVdbMap(Affine::scaleTranslate(raw->spacing, raw->origin), input.file);
    write.frame = input.frame                          ? *input.frame
                  : input.type == FieldDesc::Type::Mhd ? readMhdHeader(input).frame
                                                       : WorldFrame::Unknown;
    throwIfFailed(vdbModule().convertRaw(*raw, write, written));
    if (written.written) return written;  // else non-finite values: the dense route replaces them
  }
  GridField field = loadGridField(input);
  if (spacing) field.worldFromIndex = withSpacing(field.worldFromIndex, *spacing);
  checkVdbMap(field.worldFromIndex, input.file);
  write.frame = input.frame ? *input.frame : field.info.frame;
  if (!write.range) write.range = input.range;  // a scene's field.range counts
  throwIfFailed(vdbModule().convertDense(field, write, written));
  return written;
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

  // A level set is converted only when asked (--fog): the values change meaning.
  if (lowerExtension(options.input) == ".vdb") {
    std::string grid;
    bool levelSet = false;
    throwIfFailed(vdbModule().defaultGrid(options.input, grid, levelSet));
    if (levelSet && !options.fog)
      throw InputError(
          options.input, "",
          "grid \"" + grid + "\" is a level set; --fog converts it to a fog volume " +
              "(inside 1, a ramp across the inner half of the narrow band, outside 0)");
  }
  std::vector<AttributeDesc> attributes;
  const FieldDesc input = inputField(options.input, &attributes);
  for (const AttributeDesc& a : attributes)
    if (a.name == options.grid)
      throw InputError(options.input, a.field.path,
                       "the attribute's grid would have the density grid's name \"" + options.grid +
                           "\" (rename it, or give --grid)");

  // Atomic: the module writes a temporary file beside the output, renamed into place.
  const fs::path target(outputTarget(options.output));
  const fs::path temp = target.parent_path() /
                        ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  const TemporaryFileGuard guard(temp.string());
  VdbWrite write;
  write.file = temp.string();
  write.inputName = options.input;
  write.outputName = options.output;
  write.sourceName = fs::path(options.input).filename().string();
  write.gridName = options.grid;
  write.tolerance = float(options.tolerance);
  write.normalize = options.normalize;
  write.half = options.half;
  write.voxelSize = options.voxelSize;
  write.range = options.range;
  if (options.spacing && input.type == FieldDesc::Type::Mesh)
    throw InputError(options.input, "",
                     "--spacing sets a grid's spacing; a mesh is resampled at --voxel-size");
  auto convertOne = [&](const FieldDesc& field, VdbWrite& w) {
    return field.type == FieldDesc::Type::Mesh ? fromMesh(field, options, w)
                                               : fromGrid(field, options.spacing, w);
  };
  const VdbWritten made = convertOne(input, write);
  // Attributes (docs/design.md §1b): one grid each, named as the attribute, raw values (no
  // normalisation, no tolerance: a temperature of the background is still a temperature),
  // then every grid written together.
  std::vector<std::string> parts{temp.string()};
  std::vector<std::unique_ptr<TemporaryFileGuard>> partGuards;
  // The guards remove files on a signal only: every part goes when this scope ends, merged
  // or not (the finished file has been renamed away by then).
  struct RemoveParts {
    const std::vector<std::string>& parts;
    ~RemoveParts() {
      std::error_code ignored;
      for (const std::string& part : parts) fs::remove(part, ignored);
    }
  } removeParts{parts};
  for (std::size_t k = 0; k < attributes.size(); ++k) {
    const std::string part = temp.string() + ".attribute" + std::to_string(k);
    partGuards.push_back(std::make_unique<TemporaryFileGuard>(part));
    parts.push_back(part);
    VdbWrite w = write;
    w.file = part;
    w.gridName = attributes[k].name;
    w.tolerance = 0;
    w.normalize = false;
    w.range.reset();
    FieldDesc field = attributes[k].field;
    if (field.type == FieldDesc::Type::Vtk && isVtkUnstructured(field.file))
      field.type = FieldDesc::Type::Mesh;
    convertOne(field, w);
  }
  if (!attributes.empty()) {
    const std::string merged = temp.string() + ".merged";
    const TemporaryFileGuard mergedGuard(merged);
    throwIfFailed(vdbModule().mergeFiles(parts, merged, options.output, options.half));
    fs::rename(merged, temp, ec);
    if (ec) {
      fs::remove(merged, ec);
      throw InputError(options.output, "", "cannot write the merged grids: " + ec.message());
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw InputError(options.output, "",
                     "cannot move the finished file into place: " + ec.message());
  }
  const double denseBytes = double(made.denseVoxels) * sizeof(float),
               fileBytes = double(fs::file_size(target));
  std::cout << options.output << ": grid \"" << options.grid << "\", " << made.activeVoxels
            << " active of " << made.denseVoxels << " voxels, memory "
            << made.memoryBytes / 1048576.0 << " MiB, file " << fileBytes / 1048576.0 << " MiB ("
            << denseBytes / fileBytes << "x smaller than dense float32)\n";
  for (const AttributeDesc& a : attributes)
    std::cout << options.output << ": grid \"" << a.name << "\" (attribute of " << options.input
              << ")\n";
  return 0;
}

}  // namespace fieldray::cli
