// The colour phase shared by `render` and `color`: resolve ranges, map (emitter HSV or x-ray
// grey), draw the optional legend, and write every output with the same metadata, so both
// commands produce identical pixels for the same mapping.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fieldray/color_map.h"
#include "fieldray/image_io.h"
#include "fieldray/scene_desc.h"

namespace fieldray::cli {

/// The colour image of a property image under the scene's mode and colour block.
std::vector<float> colorize(const SceneDesc& desc, const PropertyImage& properties,
                            ColorRanges& ranges);

/// The scene and the colour ranges used, as image metadata.
void addColorMetadata(ImageMetadata& metadata, const SceneDesc& desc, const ColorRanges& ranges);

void writeColored(const std::vector<std::string>& outputs, const PropertyImage& properties,
                  const SceneDesc& desc, ImageMetadata metadata);

/// DejaVu Sans when installed, else "" (OpenImageIO's default font search).
std::string labelFont();

/// "lo hi" with 9 significant digits, for image metadata.
std::string rangeText(double lo, double hi);

/// Draws a hue scale with the hue property's range (labels when a font is found) into the
/// bottom of an interleaved RGB image.
void drawLegend(std::vector<float>& rgb, int width, int height, const ColorDesc& color,
                const ColorRanges& ranges);

}  // namespace fieldray::cli
