#include "fieldray/io/formats.h"

#include <cctype>
#include <filesystem>
#include <fstream>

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
    {".nii", {DataFormat::Nifti, T::Nifti, "nifti", "NIfTI"}},
    {".nii.gz", {DataFormat::Nifti, T::Nifti, "nifti", "NIfTI"}},
    {".dcm", {DataFormat::Dicom, T::Dicom, "dicom", "DICOM series"}},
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
  std::string ext = lowerExtension(path);
  if (ext == ".gz") ext = lowerExtension(path.substr(0, path.size() - 3)) + ext;
  for (const Row& row : kFormats)
    if (ext == row.extension) return row.info;
  const FormatInfo dicom = {DataFormat::Dicom, T::Dicom, "dicom", "DICOM series"};
  std::error_code ec;
  // Scanners write slices without an extension (or with their own); DICOM Part 10 marks them
  // at byte 128.
  auto marked = [](const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    char mark[132] = {};
    return in.read(mark, sizeof mark) && std::string(mark + 128, 4) == "DICM";
  };
  if (std::filesystem::is_directory(path, ec)) {
    // A folder is a series when one of its first files is DICOM (a DICOMDIR or a note may
    // come first).
    int looked = 0;
    for (std::filesystem::directory_iterator it(path, ec), end; !ec && it != end && looked < 16;
         it.increment(ec))
      if (it->is_regular_file(ec) && ++looked && marked(it->path())) return dicom;
    return std::nullopt;
  }
  if (ext.empty() && std::filesystem::is_regular_file(path, ec) && marked(path)) return dicom;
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
