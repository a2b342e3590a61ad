// One fuzz target per field reader: the input is a data file of FIELDRAY_FUZZ_EXTENSION
// (".vdb", ".nrrd", …, set by tests/fuzz/CMakeLists.txt), loaded by its extension and rendered
// at 6×6 pixels with the framing camera, the path of `fieldray render FILE`.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto& folder = fieldray::fuzz::inputFolder();
  const std::string file = folder.write(data, size, FIELDRAY_FUZZ_EXTENSION);
  const nlohmann::json scene = {{"field", {{"type", "auto"}, {"file", file}}},
                                {"image", {{"width", 6}, {"height", 6}}}};
  fieldray::fuzz::renderScene(scene, folder.file("scene.json"));
  return 0;
}
