#include "color_output.h"

#include <sstream>

#include "fieldray/color_map.h"

namespace fieldray::cli {
namespace {

std::string rangeText(const ValueRange& r) {
  std::ostringstream s;
  s.precision(9);
  s << r.lo << " " << r.hi;
  return s.str();
}

}  // namespace

void writeColored(const std::vector<std::string>& outputs, const PropertyImage& properties,
                  const ColorDesc& color, const nlohmann::json& scene, ImageMetadata metadata) {
  const ColorRanges ranges = resolveColorRanges(color, properties);
  const std::vector<float> rgb = applyColorMap(color, ranges, properties);
  metadata.emplace_back("fieldray:scene", scene.dump());
  metadata.emplace_back("fieldray:range:hue", rangeText(ranges.hue));
  metadata.emplace_back("fieldray:range:saturation", rangeText(ranges.saturation));
  metadata.emplace_back("fieldray:range:value", rangeText(ranges.value));
  metadata.emplace_back("Software", "fieldray");
  for (const std::string& out : outputs) writeImage(out, properties, rgb, metadata);
}

}  // namespace fieldray::cli
