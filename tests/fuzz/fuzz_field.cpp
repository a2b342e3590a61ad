// One fuzz target per field reader: the input is a data file of FIELDRAY_FUZZ_EXTENSION
// (".vdb", ".nrrd", …, set by tests/fuzz/CMakeLists.txt), loaded by its extension and rendered
// at 6×6 pixels with the framing camera, the path of `fieldray render FILE`.
#include <cstring>

#include "fieldray/io/vdb/vdb_module.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // The VDB reader lives in a module (vdb_module.h): opened before fuzzing starts, so its
  // coverage counters are registered from the first input and its load is not that input's.
  if (std::strcmp(FIELDRAY_FUZZ_EXTENSION, ".vdb") == 0) fieldray::vdbModule();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto& folder = fieldray::fuzz::inputFolder();
  const std::string file = folder.write(data, size, FIELDRAY_FUZZ_EXTENSION);
  const nlohmann::json scene = {{"field", {{"type", "auto"}, {"file", file}}},
                                {"image", {{"width", 6}, {"height", 6}}}};
  fieldray::fuzz::renderScene(scene, folder.file("scene.json"));
  return 0;
}
