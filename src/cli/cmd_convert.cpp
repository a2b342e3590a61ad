// `fieldray convert IN OUT.vdb`: any readable grid input (a .vdb, a NRRD, or a scene .json
// whose field is a grid, e.g. raw) to an OpenVDB float grid; a finite-element mesh (.vtu,
// .msh, unstructured .vtk) is resampled at --voxel-size (mesh_to_vdb.h). Values are stored unchanged;
// voxels within --tolerance of the background (0) become inactive and the tree is pruned.
// The source's extent is recorded in the grid's metadata, so the converted grid renders
// exactly like its source.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/Prune.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <iostream>

#include "commands.h"
#include "fieldray/error.h"
#include "fieldray/field_loaders.h"
#include "fieldray/mesh_to_vdb.h"
#include "fieldray/scene_parse.h"

namespace fieldray::cli {
namespace {
namespace fs = std::filesystem;

std::string lowerExtension(const std::string& file) {
  std::string ext = fs::path(file).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// The mesh field description when `input` is a mesh (file or scene), else nothing.
std::optional<FieldDesc> meshInput(const std::string& input) {
  const std::string ext = lowerExtension(input);
  FieldDesc desc;
  desc.file = input;
  desc.path = "";
  if (ext == ".vtu" || ext == ".msh" || (ext == ".vtk" && isVtkUnstructured(input))) return desc;
  if (ext == ".json") {
    const SceneDesc scene = parseScene(readJsonFile(input), input);
    if (scene.field.type == FieldDesc::Type::Mesh ||
        (scene.field.type == FieldDesc::Type::Vtk && isVtkUnstructured(scene.field.file)))
      return scene.field;
  }
  return std::nullopt;
}

GridField loadInput(const std::string& input) {
  const std::string ext = lowerExtension(input);
  FieldDesc desc;
  desc.file = input;
  desc.path = "";
  if (ext == ".vdb") return loadVdbField(desc);
  if (ext == ".nrrd" || ext == ".nhdr") return loadNrrdField(desc);
  if (ext == ".vtk") return loadVtkField(desc);
  if (ext == ".vti") return loadVtiField(desc);
  if (ext == ".sgy" || ext == ".segy") return loadSegyField(desc);
  if (ext == ".mhd" || ext == ".mha") return loadMhdField(desc);
  if (ext == ".json") {
    const SceneDesc scene = parseScene(readJsonFile(input), input);
    switch (scene.field.type) {
      case FieldDesc::Type::Raw: return loadRawField(scene.field);
      case FieldDesc::Type::Vdb: return loadVdbField(scene.field);
      case FieldDesc::Type::Nrrd: return loadNrrdField(scene.field);
      case FieldDesc::Type::Vtk: return loadVtkField(scene.field);
      case FieldDesc::Type::Vti: return loadVtiField(scene.field);
      case FieldDesc::Type::Segy: return loadSegyField(scene.field);
      case FieldDesc::Type::Mhd: return loadMhdField(scene.field);
      case FieldDesc::Type::Charges: break;
      case FieldDesc::Type::Mesh: break;
    }
    throw InputError(input, "field.type", "an analytic field has no samples to convert");
  }
  throw InputError(input, "", "unsupported input format \"" + ext + "\" (use .vdb, .nrrd, .nhdr, .vtk, .vti, .sgy, .mhd, .mha, .vtu, .msh or a scene .json)");
}

/// A converted grid and what the report and metadata need.
struct Converted {
  openvdb::FloatGrid::Ptr grid;
  openvdb::Vec3i extentMin{0, 0, 0}, extentMax{0, 0, 0};  ///< index box of the source's extent
  double lo = 0, hi = 0;                                   ///< value range
  std::size_t denseVoxels = 0;                             ///< samples of the dense equivalent
};

Converted fromGrid(const GridField& field, const ConvertOptions& options) {
  Converted out;
  out.grid = openvdb::FloatGrid::create(0.0f);
  // OpenVDB's Mat4 acts on row vectors: world = index · M.
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(c, r) = field.worldFromIndex.linear(r, c);
    m(3, r) = field.worldFromIndex.offset[r];
  }
  out.grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  const DenseSamples& s = field.samples;
  const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0), openvdb::Coord(s.nx() - 1, s.ny() - 1, s.nz() - 1));
  openvdb::tools::Dense<const float, openvdb::tools::LayoutXYZ> dense(box, s.data());
  openvdb::tools::copyFromDense(dense, *out.grid, float(options.tolerance));
  openvdb::tools::prune(out.grid->tree(), float(options.tolerance));
  out.extentMax = openvdb::Vec3i(int(field.extentMax.x()), int(field.extentMax.y()), int(field.extentMax.z()));
  out.lo = field.lo;
  out.hi = field.lo + (field.invSpan > 0 ? 1 / field.invSpan : 0);
  out.denseVoxels = s.size();
  return out;
}

Converted fromMesh(const FieldDesc& desc, const ConvertOptions& options) {
  if (!(options.voxelSize > 0)) throw InputError(options.input, "", "a mesh needs --voxel-size H (world units) to be resampled");
  TetMeshField field = loadMeshField(desc);
  field.finalize(Affine());  // the mesh's own world
  Vec3d lo = field.mesh.nodes[0], hi = lo;
  for (const Vec3d& p : field.mesh.nodes)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  const Vec3d cells = (hi - lo) / options.voxelSize;
  if ((cells.x() + 1) * (cells.y() + 1) * (cells.z() + 1) > kMaxGridSamples)
    throw InputError(options.input, "", "--voxel-size " + std::to_string(options.voxelSize) + " would make more than " +
                                            std::to_string(std::uint64_t(kMaxGridSamples)) + " voxels");
  Converted out;
  out.grid = meshToVdb(field, options.voxelSize);
  if (out.grid->activeVoxelCount() == 0)
    throw InputError(options.input, "", "no voxel centre lies inside the mesh at --voxel-size " + std::to_string(options.voxelSize));
  const openvdb::CoordBBox box = out.grid->evalActiveVoxelBoundingBox();
  out.extentMin = box.min().asVec3i();
  out.extentMax = box.max().asVec3i();
  out.lo = field.lo;
  out.hi = field.lo + (field.invSpan > 0 ? 1 / field.invSpan : 0);
  out.denseVoxels = box.volume();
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
    throw InputError(options.output, "", "output folder \"" + folder.string() + "\" does not exist");

  openvdb::initialize();
  Converted made;
  if (const auto mesh = meshInput(options.input)) {
    made = fromMesh(*mesh, options);
  } else {
    if (options.voxelSize > 0)
      throw InputError(options.input, "", "--voxel-size resamples meshes; grids keep their own voxels");
    made = fromGrid(loadInput(options.input), options);
  }
  openvdb::FloatGrid::Ptr grid = made.grid;
  grid->setName(options.grid);
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->insertMeta("fieldray:extent_min", openvdb::Vec3IMetadata(made.extentMin));
  grid->insertMeta("fieldray:extent_max", openvdb::Vec3IMetadata(made.extentMax));
  grid->insertMeta("fieldray:source", openvdb::StringMetadata(fs::path(options.input).filename().string()));
  grid->insertMeta("fieldray:value_range", openvdb::Vec2DMetadata(openvdb::Vec2d(made.lo, made.hi)));
  grid->setSaveFloatAsHalf(options.half);

  // Atomic: a temporary file beside the output, renamed into place.
  const fs::path target(options.output);
  const fs::path temp = target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  try {
    openvdb::io::File(temp.string()).write({grid});
  } catch (const openvdb::Exception& e) {
    fs::remove(temp, ec);
    throw InputError(options.output, "", std::string("cannot write VDB: ") + e.what());
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw InputError(options.output, "", "cannot move the finished file into place: " + ec.message());
  }
  const double denseBytes = double(made.denseVoxels) * sizeof(float), fileBytes = double(fs::file_size(target));
  std::cout << options.output << ": grid \"" << options.grid << "\", " << grid->activeVoxelCount() << " active of "
            << made.denseVoxels << " voxels, memory " << grid->memUsage() / 1048576.0 << " MiB, file " << fileBytes / 1048576.0
            << " MiB (" << denseBytes / fileBytes << "x smaller than dense float32)\n";
  return 0;
}

}  // namespace fieldray::cli
