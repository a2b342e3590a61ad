// Bounding meshes (PLY by fieldray's own reader, OBJ and STL through assimp): the input is a
// mesh file of FIELDRAY_FUZZ_EXTENSION, loaded and checked for closedness as a scene's `bounds`
// entry is.
#include "fieldray/io/mesh/mesh_io.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = fieldray::fuzz::inputFolder().write(data, size, FIELDRAY_FUZZ_EXTENSION);
  try {
    fieldray::TriangleMesh mesh = fieldray::loadTriangleMesh(file, "bounds[0].file");
    (void)fieldray::checkClosedMesh(mesh, file, "bounds[0].file");
  } catch (const fieldray::InputError&) {
  }
  return 0;
}
