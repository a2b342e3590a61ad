// The readers module's interface (docs/design.md §6, "Start-up"). The readers whose libraries
// are costly to load and rarely needed live in a separate shared object,
// `libfieldray_readers.so`, opened with dlopen the first time one of their files is read:
// assimp (OBJ, STL, glTF and the other mesh formats of loadTriangleMesh), teem's libnrrd (NRRD),
// niftilib (NIfTI), GDCM (DICOM) and libsegyio with FFTW (SEG-Y). Linked into the binary they cost
// every process ~17 ms before `main` and made each later dlopen (the VDB module's) bind its symbols
// through a longer scope, ~12 ms more (tests/bench/ab_startup.sh measures both).
//
// What crosses: fieldray's own plain types (FieldDesc, GridField, TriangleMesh, SegyGeometry)
// and a LatticeWindowFn, so, like the VDB module (vdb_module.h), the module accepts only the
// core of its own build, links its own hidden copy of the core code it uses, and never throws:
// each call returns a ModuleStatus that the core turns back into its own errors.
#pragma once

#include <string>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/math/geometry.h"
#include "fieldray/util/module_status.h"

namespace fieldray {

class ReadersModule {
 public:
  virtual ~ReadersModule() = default;
  /// loadTriangleMesh's formats other than PLY, through assimp (mesh_io.h).
  virtual ModuleStatus readAssimpMesh(const std::string& file, const std::string& jsonPath,
                                      TriangleMesh& out) const = 0;
  /// loadNrrdField (field_loaders.h).
  virtual ModuleStatus loadNrrd(const FieldDesc& desc, GridField& out) const = 0;
  /// loadDicomField (field_loaders.h).
  virtual ModuleStatus loadDicom(const FieldDesc& desc, GridField& out) const = 0;
  /// loadNiftiField (field_loaders.h).
  virtual ModuleStatus loadNifti(const FieldDesc& desc, GridField& out) const = 0;
  /// loadSegyField and readSegyGeometry (field_loaders.h).
  virtual ModuleStatus loadSegy(const FieldDesc& desc, const LatticeWindowFn& window,
                                GridField& out) const = 0;
  virtual ModuleStatus readSegyGeometry(const FieldDesc& desc, SegyGeometry& out) const = 0;
};

/// The module's entry point, `extern "C" const ReadersModule* fieldray_readers_module(const
/// char* buildToken)`: the module when the token is its own build's, else null.
inline constexpr const char* kReadersModuleEntry = "fieldray_readers_module";
inline constexpr const char* kReadersModuleFile = "libfieldray_readers.so";

/// The module, loaded on first use (thread-safe; plugin_module.h says where it looks).
const ReadersModule& readersModule();

}  // namespace fieldray
