// The scene parser: the input is a scene file's text; a last line that starts with "--set "
// is applied as an override first, as `fieldray render S --set KEY=VALUE` does. Scenes that
// parse are rendered at 4×4 (their image size and frames replaced) when their field is the
// analytic one; data files are the other targets' business.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto& folder = fieldray::fuzz::inputFolder();
  std::string text(reinterpret_cast<const char*>(data), size), assignment;
  const auto lastLine = text.rfind("\n--set ");
  if (lastLine != std::string::npos) {
    assignment = text.substr(lastLine + 7);
    text.resize(lastLine);
  }
  const std::string file = folder.file("scene.json");
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  try {
    nlohmann::json scene = fieldray::readJsonFile(file);
    if (!assignment.empty()) fieldray::applyOverride(scene, assignment);
    const fieldray::SceneDesc parsed = fieldray::parseScene(scene, file);
    if (parsed.field.type != fieldray::FieldDesc::Type::Charges || !scene.is_object()) return 0;
    scene["image"] = {{"width", 4}, {"height", 4}};
    scene.erase("animation");
    scene.erase("bounds");
    fieldray::fuzz::renderScene(scene, file);
  } catch (const fieldray::InputError&) {
  }
  return 0;
}
