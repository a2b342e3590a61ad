// The one table from a data file's extension to its format: scene parsing (`"type": "auto"`),
// `convert`, `info` and the mesh readers all look formats up here. To add a file format: a
// reader under io/, a row in formats.cpp, and the cases the compiler then asks for.
#pragma once

#include <optional>
#include <string>

#include "fieldray/io/field_desc.h"

namespace fieldray {

enum class DataFormat { Vdb, Nrrd, LegacyVtk, Vti, MetaImage, Nifti, Dicom, Segy, Vtu, Gmsh };

struct FormatInfo {
  DataFormat format;
  FieldDesc::Type fieldType;  ///< a legacy VTK file may still turn out to be a mesh
  const char* sceneType;      ///< the scene's field.type for it
  const char* description;
};

/// The lower-case extension of a path, with its dot ("" when it has none).
std::string lowerExtension(const std::string& path);

/// The format of a file by its extension (`.nii.gz` counts as one), or nullopt; a folder, or a
/// file without a known extension that holds DICOM's "DICM" mark, is a DICOM series.
std::optional<FormatInfo> formatOfFile(const std::string& path);

/// Every extension of the table, for messages: ".vdb, .nrrd, …, .msh".
std::string knownExtensions();

/// Whether `path` names a surface mesh by its extension (.obj, .ply, .stl, .gltf, .glb, .off):
/// a bounding solid (`bounds`), not a field.
bool isSurfaceMeshFile(const std::string& path);
/// "surface meshes .obj, .ply, …" for messages.
inline constexpr const char* kSurfaceMeshExtensions = ".obj, .ply, .stl, .gltf, .glb, .off";

}  // namespace fieldray
