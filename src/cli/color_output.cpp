#include "color_output.h"

#include "fieldray/color/colorize.h"

namespace fieldray::cli {

void writeColored(const std::vector<std::string>& outputs, const PropertyImage& properties,
                  const SceneDesc& desc, ImageMetadata metadata) {
  ColorRanges ranges;
  const std::vector<float> rgb = colorize(desc.color, desc.mode, desc.xray, properties, ranges);
  addColorMetadata(metadata, desc.source.dump(), ranges);
  writeImages(outputs, properties.width, properties.height, rgb, propertyChannels(properties),
              metadata);
}

}  // namespace fieldray::cli
