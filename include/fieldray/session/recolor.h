// The colour phase again, on properties traced earlier (docs/design.md §4): a saved `.exr`
// carries its scene in metadata, so `fieldray color` and the Python module's
// Properties.recolor re-map M, D, I, C, A under a changed `color` block without re-tracing,
// and produce the pixels and metadata a render with that block would have.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fieldray/color/colorize.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/io/image/property_image.h"
#include "fieldray/scene/scene_desc.h"

namespace fieldray {

/// A property image read back with the scene it was rendered from.
struct SavedProperties {
  PropertyImage properties;
  nlohmann::json scene;  ///< "fieldray:scene", with a `color` block (empty when it had none)
  ImageMetadata kept;    ///< the metadata that does not depend on the colour mapping
};

/// Reads an `.exr` written by a render; errors name `path`.
SavedProperties readSavedProperties(const std::string& path);

/// The metadata of `metadata` that stays when only the colour changes (range, model).
ImageMetadata colorIndependentMetadata(const ImageMetadata& metadata);

/// The legend's units as a render recorded them in `metadata` (images from before they were
/// recorded: the raw range only, fitted lengths).
LegendUnits legendUnitsOf(const ImageMetadata& metadata, const SceneDesc& desc);

struct ColoredImage {
  std::vector<float> rgb;  ///< interleaved, [0, 1]
  ImageMetadata metadata;  ///< `kept` plus the scene and the colour ranges used
};

/// The colour image of `properties` under the mode and `color` block of `scene` (parsed as
/// from `file`; no data file is opened).
ColoredImage recolor(const PropertyImage& properties, const nlohmann::json& scene,
                     const std::string& file, ImageMetadata kept);

}  // namespace fieldray
