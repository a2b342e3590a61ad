#include "fieldray/session/recolor.h"

#include <cmath>
#include <sstream>

#include "fieldray/color/colorize.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"
#include "fieldray/util/float_environment.h"

namespace fieldray {

LegendUnits legendUnitsOf(const ImageMetadata& metadata, const SceneDesc& desc) {
  LegendUnits units;
  for (const auto& [key, value] : metadata) {
    std::istringstream in(value);
    if (key == "fieldray:field_range") in >> units.fieldLo >> units.fieldHi;
    if (key == "fieldray:world_per_fitted") in >> units.worldPerFitted;
    if (key == "fieldray:field_name") units.fieldName = value;
    if (key == "fieldray:field_units") units.fieldUnits = value;
  }
  if (!std::isfinite(units.fieldLo) || !std::isfinite(units.fieldHi)) units = LegendUnits{};
  if (!(units.worldPerFitted > 0) || !std::isfinite(units.worldPerFitted)) units.worldPerFitted = 1;
  units.transfer = !desc.field.transfer.empty();
  return units;
}

ImageMetadata colorIndependentMetadata(const ImageMetadata& metadata) {
  ImageMetadata kept;
  for (const auto& [key, value] : metadata)
    if (key == "fieldray:field_range" || key == "fieldray:model" ||
        key == "fieldray:world_per_fitted" || key == "fieldray:field_name" ||
        key == "fieldray:field_units" || key == "fieldray:frame")
      kept.emplace_back(key, value);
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
  // An image made with the automatic look keeps it: keys set on it replace only its choices.
  colorBlockAsObject(saved.scene);
  saved.kept = colorIndependentMetadata(metadata);
  return saved;
}

ColoredImage recolor(const PropertyImage& properties, const nlohmann::json& scene,
                     const std::string& file, ImageMetadata kept) {
  const DefaultFloatEnvironment environment;
  std::vector<std::string> attributes;
  for (const AttributeChannels& a : properties.attributes) attributes.push_back(a.name);
  const SceneDesc desc = [&] {
    try {
      return parseScene(scene, file);
    } catch (const InputError& e) {
      // A colour channel's property: say which attribute channels this image has.
      if (attributes.empty() || e.jsonPath().rfind("color.", 0) != 0) throw;
      std::string names;
      for (const std::string& a : attributes)
        names += (names.empty() ? "" : ", ") + a + ".peak, " + a + ".mean";
      throw InputError(e.file(), e.jsonPath(),
                       e.message() + " (this image's attribute channels: " + names + ")");
    }
  }();
  checkAttributeChannels(desc.color, attributes, file, "this image's attribute channels");
  ColoredImage out;
  ColorRanges ranges;
  const LegendUnits units = legendUnitsOf(kept, desc);
  ColorDesc used;
  out.rgb = colorize(desc.color, desc.mode, desc.xray, properties, ranges, units, &used);
  out.metadata = std::move(kept);
  addColorMetadata(out.metadata, desc.source.dump(), used, ranges);
  addLegendMetadata(out.metadata, desc.mode, desc.xray, used, ranges, units, properties.width,
                    properties.height);
  return out;
}

}  // namespace fieldray
