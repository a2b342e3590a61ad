// The colour phase of a property image, shared by every render and by `fieldray color`:
// resolve the ranges, map (the emitter's HSV, or the x-ray's grey), draw the optional legend,
// and describe it in metadata, so both produce identical pixels for the same mapping.
#pragma once

#include <string>
#include <vector>

#include "fieldray/color/color_map.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/scene/scene_desc.h"

namespace fieldray {

/// The colour image of a property image under a mode (emitter HSV, or x-ray grey) and colour
/// block; `ranges` receives the ranges used.
std::vector<float> colorize(const ColorDesc& color, Mode mode, const XrayDesc& xray,
                            const PropertyImage& properties, ColorRanges& ranges);

/// The scene and the colour ranges used, as image metadata.
void addColorMetadata(ImageMetadata& metadata, const std::string& sceneJson,
                      const ColorRanges& ranges);

/// DejaVu Sans when installed, else "" (OpenImageIO's default font search).
std::string labelFont();

/// "lo hi" with 9 significant digits, for image metadata.
std::string rangeText(double lo, double hi);

/// Draws a hue scale with the hue property's range (labels when a font is found) into the
/// bottom of an interleaved RGB image.
void drawLegend(std::vector<float>& rgb, int width, int height, const ColorDesc& color,
                const ColorRanges& ranges);

}  // namespace fieldray
