#include "color_output.h"
#include "commands.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"

namespace fieldray::cli {

int runColor(const ColorOptions& options) {
  for (const std::string& out : options.outputs) {
    checkOutputPath(out);
    if (out == options.input) throw InputError(out, "", "output would overwrite the input");
  }
  ImageMetadata metadata;
  const PropertyImage properties = readPropertyImage(options.input, metadata);
  nlohmann::json scene = nlohmann::json::object();
  for (const auto& [key, value] : metadata) {
    if (key != "fieldray:scene") continue;
    checkJsonNesting(value, options.input);
    try {
      scene = nlohmann::json::parse(value);
    } catch (const nlohmann::json::exception&) {
      throw InputError(options.input, "", "metadata fieldray:scene is not valid JSON");
    }
  }
  if (!scene.is_object())
    throw InputError(options.input, "", "metadata fieldray:scene is not a JSON object");
  if (!scene.contains("color")) scene["color"] = nlohmann::json::object();
  for (const std::string& assignment : options.overrides) {
    if (assignment.rfind("color.", 0) != 0)
      throw InputError(
          "", "", "--set: fieldray color only changes color.* keys, got \"" + assignment + "\"");
    applyOverride(scene, assignment);
  }
  // The stored scene names the mode and the mapping; parsing opens no data file.
  const SceneDesc desc = parseScene(scene, options.input);
  ImageMetadata kept;
  for (const auto& [key, value] : metadata)
    if (key == "fieldray:field_range" || key == "fieldray:model") kept.emplace_back(key, value);
  writeColored(options.outputs, properties, desc, kept);
  return 0;
}

}  // namespace fieldray::cli
