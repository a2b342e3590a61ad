// `fieldray convert IN OUT.vdb`: any readable grid input (a .vdb, a NRRD, or a scene .json
// whose field is a grid, e.g. raw) to an OpenVDB float grid. Values are stored unchanged;
// voxels within --tolerance of the background (0) become inactive and the tree is pruned.
// The source's extent is recorded in the grid's metadata, so the converted grid renders
// exactly like its source.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/Prune.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "commands.h"
#include "fieldray/error.h"
#include "fieldray/field_loaders.h"
#include "fieldray/scene_parse.h"

namespace fieldray::cli {
namespace {
namespace fs = std::filesystem;

GridField loadInput(const std::string& input) {
  std::string ext = fs::path(input).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  FieldDesc desc;
  desc.file = input;
  desc.path = "";
  if (ext == ".vdb") return loadVdbField(desc);
  if (ext == ".nrrd" || ext == ".nhdr") return loadNrrdField(desc);
  if (ext == ".vtk") return loadVtkField(desc);
  if (ext == ".sgy" || ext == ".segy") return loadSegyField(desc);
  if (ext == ".mhd" || ext == ".mha") return loadMhdField(desc);
  if (ext == ".json") {
    const SceneDesc scene = parseScene(readJsonFile(input), input);
    switch (scene.field.type) {
      case FieldDesc::Type::Raw: return loadRawField(scene.field);
      case FieldDesc::Type::Vdb: return loadVdbField(scene.field);
      case FieldDesc::Type::Nrrd: return loadNrrdField(scene.field);
      case FieldDesc::Type::Vtk: return loadVtkField(scene.field);
      case FieldDesc::Type::Segy: return loadSegyField(scene.field);
      case FieldDesc::Type::Mhd: return loadMhdField(scene.field);
      case FieldDesc::Type::Charges: break;
      case FieldDesc::Type::Mesh: break;
    }
    throw InputError(input, "field.type", "an analytic field has no samples to convert");
  }
  throw InputError(input, "", "unsupported input format \"" + ext + "\" (use .vdb, .nrrd, .nhdr, .vtk, .sgy, .mhd, .mha or a scene .json)");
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

  const GridField field = loadInput(options.input);
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName(options.grid);
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  // OpenVDB's Mat4 acts on row vectors: world = index · M.
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(c, r) = field.worldFromIndex.linear(r, c);
    m(3, r) = field.worldFromIndex.offset[r];
  }
  grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  const DenseSamples& s = field.samples;
  const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0), openvdb::Coord(s.nx() - 1, s.ny() - 1, s.nz() - 1));
  openvdb::tools::Dense<const float, openvdb::tools::LayoutXYZ> dense(box, s.data());
  openvdb::tools::copyFromDense(dense, *grid, float(options.tolerance));
  openvdb::tools::prune(grid->tree(), float(options.tolerance));
  const openvdb::Vec3i extentMax(int(field.extentMax.x()), int(field.extentMax.y()), int(field.extentMax.z()));
  grid->insertMeta("fieldray:extent_min", openvdb::Vec3IMetadata(openvdb::Vec3i(0, 0, 0)));
  grid->insertMeta("fieldray:extent_max", openvdb::Vec3IMetadata(extentMax));
  grid->insertMeta("fieldray:source", openvdb::StringMetadata(fs::path(options.input).filename().string()));
  const double hi = field.lo + (field.invSpan > 0 ? 1 / field.invSpan : 0);
  grid->insertMeta("fieldray:value_range", openvdb::Vec2DMetadata(openvdb::Vec2d(field.lo, hi)));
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
  const double denseBytes = double(s.size()) * sizeof(float), fileBytes = double(fs::file_size(target));
  std::cout << options.output << ": grid \"" << options.grid << "\", " << grid->activeVoxelCount() << " active of "
            << s.size() << " voxels, memory " << grid->memUsage() / 1048576.0 << " MiB, file " << fileBytes / 1048576.0
            << " MiB (" << denseBytes / fileBytes << "x smaller than dense float32)\n";
  return 0;
}

}  // namespace fieldray::cli
