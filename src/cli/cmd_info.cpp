// `fieldray info FILE`: what a data file holds. VDB: every grid with its type, class, voxel
// size, index bbox, active voxels, value range and memory.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "fieldray/field/tet_mesh.h"
#include "fieldray/io/formats.h"
#include "fieldray/io/mesh/mesh_io.h"
#include "fieldray/io/mesh/tet_mesh_files.h"
#include "fieldray/io/vdb/vdb_module.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/session/recolor.h"
#include "fieldray/util/error.h"

namespace fieldray::cli {
namespace {

void printVdb(const std::string& path) {
  std::string text;
  const ModuleStatus status = vdbModule().describe(path, text);
  std::cout << text;
  throwIfFailed(status);
}

/// What the world axes of a frame mean, for `info`.
std::string frameDescription(WorldFrame frame) {
  switch (frame) {
    case WorldFrame::LPS:
      return "LPS mm (patient: +x left, +y posterior, +z superior); seen from the front";
    case WorldFrame::RAS:
      return "RAS mm (patient: +x right, +y anterior, +z superior); seen from the front";
    case WorldFrame::ZUp:
      return "z-up (Blender)";
    case WorldFrame::DepthDown:
      return "depth-down (+z is time or depth, drawn downwards)";
    case WorldFrame::Unknown:
      break;
  }
  return "y-up (the file states no frame; field.frame sets one)";
}

/// A dense data file (NRRD, legacy VTK, SEG-Y): dims, index → world map, value range.
void printGrid(const std::string& path, const std::string& kind, const GridField& grid) {
  const Vec3d n = grid.extentMax + Vec3d(1, 1, 1);
  const Affine& m = grid.worldFromIndex;
  std::cout << path << ": " << kind << "\n"
            << "  dims          " << n.x() << " x " << n.y() << " x " << n.z() << "\n"
            << "  spacing       " << Vec3d(m.linear(0, 0), m.linear(1, 0), m.linear(2, 0)).length()
            << " " << Vec3d(m.linear(0, 1), m.linear(1, 1), m.linear(2, 1)).length() << " "
            << Vec3d(m.linear(0, 2), m.linear(1, 2), m.linear(2, 2)).length() << "\n"
            << "  origin        " << m.offset << "\n"
            << "  axes          i " << m.applyLinear(Vec3d(1, 0, 0)).unitSafe() << ", j "
            << m.applyLinear(Vec3d(0, 1, 0)).unitSafe() << ", k "
            << m.applyLinear(Vec3d(0, 0, 1)).unitSafe() << "\n"
            << "  frame         " << frameDescription(grid.info.frame) << "\n"
            << (grid.info.spaceNote.empty() ? "" : "  space         " + grid.info.spaceNote + "\n")
            << "  value range   " << grid.valueRange.lo << " " << grid.valueRange.hi << "\n"
            << "  memory        " << grid.samples.size() * sizeof(float) / (1024.0 * 1024.0)
            << " MiB as float32\n";
}

/// A structured VTK file's point arrays: the first renders unless field.array picks another.
void printGridArrays(const std::vector<VtkGridArray>& arrays) {
  for (const VtkGridArray& a : arrays)
    std::cout << "  arrays        \"" << a.name << "\": point data, " << a.components
              << (a.components == 1 ? " component" : " components (its magnitude renders)")
              << ", range " << a.lo << " " << a.hi << "\n";
  if (arrays.size() > 1)
    std::cout << "  array         the first renders; field.array picks another\n";
}

/// The survey behind a SEG-Y cube's lattice: line numbers, sorting, the sample interval.
void printSegyGeometry(const SegyGeometry& g) {
  auto lines = [](const SegyGeometry::Lines& l) {
    return std::to_string(l.first) + " - " + std::to_string(l.last) + " (" +
           std::to_string(l.count) + ")";
  };
  std::cout << "  inlines       " << lines(g.inlines) << "\n"
            << "  crosslines    " << lines(g.crosslines) << "\n"
            << "  sorting       " << (g.inlineSorted ? "inline" : "crossline") << "\n"
            << "  samples       " << g.samples << " per trace, format " << g.format << "\n";
  if (g.sampleInterval > 0)  // the header's unit: µs for time data (depth data: mm or mft)
    std::cout << "  interval      " << g.sampleInterval << " us = " << g.sampleInterval / 1000
              << " ms per sample (depth data: " << (g.measurement == 2 ? "feet" : "metres")
              << " x 1000)\n";
  const char* unit = g.measurement == 2 ? " ft" : g.measurement == 1 ? " m" : "";
  if (g.headerSpacing)
    std::cout << "  bins          " << g.binCrossline << unit << " along a crossline step, "
              << g.binInline << unit << " along an inline step (trace coordinates)\n"
              << "  spacing used  " << g.headerSpacing->x() << " " << g.headerSpacing->y() << " "
              << g.headerSpacing->z()
              << " (bins, and 1 ms as 1 unit) unless field.spacing gives one\n";
  else
    std::cout << "  spacing used  1 1 1 (the headers hold no usable trace coordinates) unless "
                 "field.spacing gives one\n";
}

/// A finite-element mesh: what was read and how it became tets.
void printMesh(const std::string& path, const FieldDesc& desc) {
  const TetMeshField field = loadMeshField(desc);
  Vec3d lo, hi;
  field.nodeBounds(lo, hi);
  std::cout << path << ": finite-element mesh\n"
            << "  nodes         " << field.mesh.nodes.size() << " (used by tets)\n"
            << "  tets          " << field.tets.size() << " linear\n"
            << "  boundary      " << field.boundaryFaces.size() << " faces\n"
            << "  bounds        " << lo << " - " << hi << "\n"
            << "  array         \"" << field.mesh.arrayName << "\" ("
            << (field.mesh.arrayWasPerCell ? "cell" : "point") << " data; field.array picks "
            << "another)\n"
            << "  value range   " << field.valueRange.lo << " " << field.valueRange.hi << "\n";
  for (const std::string& note : field.mesh.notes) std::cout << "  note          " << note << "\n";
  for (const std::string& repair : field.mesh.repairs)
    std::cout << "  repaired      " << repair << "\n";
  // Every array of the file (a legacy FIELD block holds several), rendered one or not.
  for (const UnstructuredCells::Array& a : readMeshCells(path, desc.path + ".file").arrays) {
    const auto [lo, hi] = std::minmax_element(a.values.begin(), a.values.end());
    std::cout << "  arrays        \"" << a.name << "\": " << (a.perCell ? "cell" : "point")
              << " data, " << a.components << (a.components == 1 ? " component" : " components")
              << (a.components > 1 ? " (its magnitude renders)" : "");
    if (lo != a.values.end()) std::cout << ", range " << *lo << " " << *hi;
    std::cout << "\n";
  }
  std::cout << "  attributes    any point array beside the field: \"attributes\": {\"NAME\": "
               "{\"array\": \"ARRAY\"}} (docs: field.attributes)\n";
}

/// A scene file: what its field became after loading (works for every field type).
void printScene(const std::string& path) {
  const SceneDesc desc = parseScene(readJsonFile(path), path);
  const auto scene = buildScene(desc);
  const SceneData& data = *scene->data;
  const View& view = scene->view;
  std::cout << path << ": scene\n";
  if (const auto* grid = std::get_if<GridField>(&data.field)) {
    const Vec3d n = grid->extentMax + Vec3d(1, 1, 1);
    std::cout << "  field         grid (" << desc.field.file << ")\n"
              << "  samples       " << n.x() << " x " << n.y() << " x " << n.z()
              << " in the extent, " << grid->samples.size() * sizeof(float) / (1024.0 * 1024.0)
              << " MiB dense\n"
              << "  empty space   " << (grid->activeSpans ? "skipped by HDDA" : "marched") << "\n"
              << "  step          " << view.step << " (fitted world units)\n";
  } else if (const auto* sparse = std::get_if<SparseGridField>(&data.field)) {
    const Vec3d n = sparse->extentMax - sparse->extentMin + Vec3d(1, 1, 1);
    std::cout << "  field         sparse grid (" << desc.field.file << ")\n"
              << "  extent        " << n.x() << " x " << n.y() << " x " << n.z() << " voxels\n"
              << "  leaves        " << sparse->samples.leafCount()
              << " of 8^3 voxels, read in place, " << sparse->samples.bytes() / (1024.0 * 1024.0)
              << " MiB held\n"
              << "  empty space   " << (sparse->activeSpans ? "skipped by HDDA" : "marched") << "\n"
              << "  step          " << view.step << " (fitted world units)\n";
  } else if (const auto* mesh = std::get_if<TetMeshField>(&data.field)) {
    std::cout << "  field         mesh (" << desc.field.file << "), " << mesh->tets.size()
              << " tets, array \"" << mesh->mesh.arrayName << "\"\n"
              << "  traversal     exact tet walk (no step)\n";
  } else if (const auto* charges = std::get_if<ChargesField>(&data.field)) {
    std::cout << "  field         " << charges->charges.size() << " point charges, analytic\n"
              << "  step          " << view.step << " (fitted world units)\n";
  }
  for (std::size_t k = 0; k < data.attributes.size(); ++k) {
    const FieldDesc& a = desc.attributes[k].field;
    const ValueRange r =
        std::visit([](const auto& f) { return f.valueRange; }, data.attributes[k].field);
    std::cout << "  attribute     " << data.attributes[k].name << " ("
              << (a.file.empty() ? "analytic" : a.file)
              << (a.grid.empty() ? "" : ", grid \"" + a.grid + "\"")
              << (a.array.empty() ? "" : ", array \"" + a.array + "\"") << "), range " << r.lo
              << " " << r.hi << "; properties " << attributeChannel(data.attributes[k].name, false)
              << ", " << attributeChannel(data.attributes[k].name, true) << "\n";
  }
  std::cout << "  range         " << view.normalization.lo << " " << view.normalization.hi() << "\n"
            << "  fit           scale " << data.fitScale << " about " << data.fitCentre << "\n"
            << "  camera eye    " << view.camera.eye << " target " << view.camera.target << "\n";
}

/// A surface mesh (a bounding solid): what `bounds` would make of it.
void printSurfaceMesh(const std::string& file) {
  TriangleMesh mesh = loadTriangleMesh(file, "");
  const std::size_t vertices = mesh.vertices.size(), triangles = mesh.triangles.size();
  Vec3d lo, hi;
  meshBounds(mesh, lo, hi);
  std::cout << file << ": surface mesh (assimp)\n"
            << "  vertices      " << vertices << "\n"
            << "  triangles     " << triangles << "\n"
            << "  bounds        " << lo << " - " << hi << " (file coordinates)\n";
  try {
    const MeshReport report = checkClosedMesh(mesh, file, "");
    std::cout << "  closed        yes: usable as a bounding solid, volume " << report.volume
              << (report.flipped ? " (faces inward: bounds flips it)" : "") << "\n";
    if (report.weldedVertices || report.droppedDegenerate)
      std::cout << "  repairs       " << report.weldedVertices << " vertices welded, "
                << report.droppedDegenerate << " degenerate triangles dropped\n";
  } catch (const InputError& e) {
    std::cout << "  closed        no: " << e.message() << "\n";
  }
}

/// A property image written by render: channels, ranges and the settings it recorded.
void printPropertyImage(const std::string& file) {
  const SavedProperties saved = readSavedProperties(file);
  const PropertyImage& p = saved.properties;
  std::cout << file << ": fieldray property image, " << p.width << " x " << p.height << "\n";
  for (const NamedChannel& c : propertyChannels(p)) {
    const auto [mn, mx] = std::minmax_element(c.values->begin(), c.values->end());
    std::cout << "  channel " << c.name
              << std::string(c.name.size() < 10 ? 10 - c.name.size() : 1, ' ') << *mn << " " << *mx
              << "\n";
  }
  for (const auto& [key, value] : saved.kept) std::cout << "  " << key << "  " << value << "\n";
  std::cout << "  mode          " << saved.scene.value("mode", "emitter") << "\n"
            << "  color         " << saved.scene["color"].dump() << "\n";
}

}  // namespace

int runInfo(const std::string& file) {
  if (std::filesystem::is_directory(file) && !formatOfFile(file))
    throw InputError(file, "", "is a directory (and not a DICOM series)");
  if (!std::filesystem::is_regular_file(file) && !std::filesystem::is_directory(file))
    throw InputError(file, "", "no such file");
  const std::string ext = lowerExtension(file);
  if (ext == ".json") {
    printScene(file);
    return 0;
  }
  if (ext == ".exr") {
    printPropertyImage(file);
    return 0;
  }
  if (isSurfaceMeshFile(file)) {
    printSurfaceMesh(file);
    return 0;
  }
  const auto format = formatOfFile(file);
  if (!format)
    throw InputError(file, "",
                     "unsupported format \"" + ext + "\" (info reads " + knownExtensions() +
                         ", scene .json, property images .exr and surface meshes " +
                         kSurfaceMeshExtensions + ")");
  FieldDesc desc;
  desc.file = file;
  switch (format->format) {
    case DataFormat::Vdb:
      printVdb(file);
      break;
    case DataFormat::Nrrd:
      printGrid(file, format->description, loadNrrdField(desc));
      break;
    case DataFormat::LegacyVtk:
      if (isVtkUnstructured(file))
        printMesh(file, desc);
      else {
        printGrid(file, "legacy VTK STRUCTURED_POINTS", loadVtkField(desc));
        printGridArrays(listVtkFieldArrays(desc));
      }
      break;
    case DataFormat::Vti:
      printGrid(file, format->description, loadVtiField(desc));
      printGridArrays(listVtiFieldArrays(desc));
      break;
    case DataFormat::MetaImage:
      printGrid(file, format->description, loadMhdField(desc));
      break;
    case DataFormat::Nifti:
      printGrid(file, format->description, loadNiftiField(desc));
      break;
    case DataFormat::Dicom:
      printGrid(file, format->description, loadDicomField(desc));
      break;
    case DataFormat::Segy:
      printGrid(file, "SEG-Y (i = crossline, j = inline, k = sample)", loadSegyField(desc));
      printSegyGeometry(readSegyGeometry(desc));
      break;
    case DataFormat::Vtu:
    case DataFormat::Gmsh:
      printMesh(file, desc);
      break;
  }
  return 0;
}

}  // namespace fieldray::cli
