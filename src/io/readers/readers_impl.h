// The readers module's own functions (readers_module.h), each called through its entry point.
// They have names of their own so that the core's wrappers of the same job (loadNrrdField, …),
// which the module's copy of the core may also hold, never clash with them.
#pragma once

#include <string>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/math/geometry.h"

namespace fieldray::readers {

/// mesh_assimp.cpp: every mesh of a file through assimp, as loadTriangleMesh documents.
TriangleMesh readAssimpMesh(const std::string& file, const std::string& jsonPath);
/// nrrd_field.cpp
GridField loadNrrd(const FieldDesc& desc);
/// dicom_field.cpp
GridField loadDicom(const FieldDesc& desc);
/// nifti_field.cpp
GridField loadNifti(const FieldDesc& desc);
/// segy_field.cpp
GridField loadSegy(const FieldDesc& desc, const LatticeWindowFn& window);
SegyGeometry readSegyGeometry(const FieldDesc& desc);

}  // namespace fieldray::readers
