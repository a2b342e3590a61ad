#include "fieldray/io/formats.h"

#include <cctype>
#include <filesystem>

namespace fieldray {
namespace {

struct Row {
  const char* extension;
  FormatInfo info;
};

using T = FieldDesc::Type;
const Row kFormats[] = {
    {".vdb", {DataFormat::Vdb, T::Vdb, "vdb", "OpenVDB"}},
    {".nrrd", {DataFormat::Nrrd, T::Nrrd, "nrrd", "NRRD"}},
    {".nhdr", {DataFormat::Nrrd, T::Nrrd, "nrrd", "NRRD"}},
    {".vtk", {DataFormat::LegacyVtk, T::Vtk, "vtk", "legacy VTK"}},
    {".vti", {DataFormat::Vti, T::Vti, "vti", "VTK XML image data"}},
    {".mhd", {DataFormat::MetaImage, T::Mhd, "mhd", "MetaImage"}},
    {".mha", {DataFormat::MetaImage, T::Mhd, "mhd", "MetaImage"}},
    {".sgy", {DataFormat::Segy, T::Segy, "segy", "SEG-Y"}},
    {".segy", {DataFormat::Segy, T::Segy, "segy", "SEG-Y"}},
    {".vtu", {DataFormat::Vtu, T::Mesh, "mesh", "VTK XML unstructured grid"}},
    {".msh", {DataFormat::Gmsh, T::Mesh, "mesh", "Gmsh mesh"}},
};

}  // namespace

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::optional<FormatInfo> formatOfFile(const std::string& path) {
  const std::string ext = lowerExtension(path);
  for (const Row& row : kFormats)
    if (ext == row.extension) return row.info;
  return std::nullopt;
}

bool isSurfaceMeshFile(const std::string& path) {
  const std::string ext = lowerExtension(path);
  for (const char* mesh : {".obj", ".ply", ".stl", ".gltf", ".glb", ".off"})
    if (ext == mesh) return true;
  return false;
}

std::string knownExtensions() {
  std::string list;
  for (const Row& row : kFormats) list += (list.empty() ? "" : ", ") + std::string(row.extension);
  return list;
}

}  // namespace fieldray
