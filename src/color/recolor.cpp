#include "fieldray/color/recolor.h"

#include "fieldray/color/colorize.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"
#include "fieldray/util/float_environment.h"

namespace fieldray {

ImageMetadata colorIndependentMetadata(const ImageMetadata& metadata) {
  ImageMetadata kept;
  for (const auto& [key, value] : metadata)
    if (key == "fieldray:field_range" || key == "fieldray:model") kept.emplace_back(key, value);
  return kept;
}

SavedProperties readSavedProperties(const std::string& path) {
  SavedProperties saved;
  ImageMetadata metadata;
  saved.properties = readPropertyImage(path, metadata);
  saved.scene = nlohmann::json::object();
  for (const auto& [key, value] : metadata) {
    if (key != "fieldray:scene") continue;
    checkJsonNesting(value, path);
    try {
      saved.scene = nlohmann::json::parse(value);
    } catch (const nlohmann::json::exception&) {
      throw InputError(path, "", "metadata fieldray:scene is not valid JSON");
    }
  }
  if (!saved.scene.is_object())
    throw InputError(path, "", "metadata fieldray:scene is not a JSON object");
  if (!saved.scene.contains("color")) saved.scene["color"] = nlohmann::json::object();
  saved.kept = colorIndependentMetadata(metadata);
  return saved;
}

ColoredImage recolor(const PropertyImage& properties, const nlohmann::json& scene,
                     const std::string& file, ImageMetadata kept) {
  const DefaultFloatEnvironment environment;
  const SceneDesc desc = parseScene(scene, file);
  ColoredImage out;
  ColorRanges ranges;
  out.rgb = colorize(desc.color, desc.mode, desc.xray, properties, ranges);
  out.metadata = std::move(kept);
  addColorMetadata(out.metadata, desc.source.dump(), ranges);
  return out;
}

}  // namespace fieldray
