#include "fieldray/color/colorize.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <filesystem>
#include <sstream>

namespace fieldray {
namespace {

std::string shortNumber(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

}  // namespace

std::string labelFont() {
  const char* dejavu = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  return std::filesystem::exists(dejavu) ? dejavu : "";
}

std::string rangeText(double lo, double hi) {
  std::ostringstream s;
  s.precision(9);
  s << lo << " " << hi;
  return s.str();
}

std::vector<float> colorize(const ColorDesc& color, Mode mode, const XrayDesc& xray,
                            const PropertyImage& properties, ColorRanges& ranges) {
  ranges = resolveColorRanges(color, properties);
  if (mode == Mode::Xray) {
    // The attenuated line integral as grey: e^(−τΛ) = 1 − A (dark where dense).
    std::vector<float> rgb(3 * properties.pixelCount());
    for (std::size_t i = 0; i < properties.pixelCount(); ++i) {
      const float v = xray.invert ? properties.A[i] : 1 - properties.A[i];
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = v;
    }
    return rgb;
  }
  std::vector<float> rgb = applyColorMap(color, ranges, properties);
  if (color.legend) drawLegend(rgb, properties.width, properties.height, color, ranges);
  return rgb;
}

void drawLegend(std::vector<float>& rgb, int width, int height, const ColorDesc& color,
                const ColorRanges& ranges) {
  const int barHeight = std::max(6, height / 40), margin = std::max(4, height / 50);
  const int x0 = width / 5, x1 = width - width / 5,
            y1 = height - margin - std::max(12, height / 20), y0 = y1 - barHeight;
  if (x1 <= x0 || y0 < 0) return;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const double f = double(x - x0) / std::max(1, x1 - x0 - 1);
      hsvToRgb(color.hueLow + (color.hueHigh - color.hueLow) * f, 1, 1,
               &rgb[3 * (std::size_t(y) * width + x)]);
    }
  if (color.hue.source != ChannelDesc::Source::Property) return;
  // Labels: OpenImageIO's text rendering, with DejaVu Sans when installed (else its default).
  OIIO::ImageBuf buf(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT), rgb.data());
  const std::string font = labelFont();
  const int size = std::max(10, height / 32);
  const float white[3] = {1, 1, 1};
  const std::string name = propertyName(color.hue.property);
  // A failure to find a font only loses the labels.
  OIIO::ImageBufAlgo::render_text(buf, x0, y1 + size + 2, name + " " + shortNumber(ranges.hue.lo),
                                  size, font, white);
  OIIO::ImageBufAlgo::render_text(buf, x1, y1 + size + 2, shortNumber(ranges.hue.hi), size, font,
                                  white, OIIO::ImageBufAlgo::TextAlignX::Right);
}

void addColorMetadata(ImageMetadata& metadata, const std::string& sceneJson,
                      const ColorRanges& ranges) {
  metadata.emplace_back("fieldray:scene", sceneJson);
  metadata.emplace_back("fieldray:range:hue", rangeText(ranges.hue.lo, ranges.hue.hi));
  metadata.emplace_back("fieldray:range:saturation",
                        rangeText(ranges.saturation.lo, ranges.saturation.hi));
  metadata.emplace_back("fieldray:range:value", rangeText(ranges.value.lo, ranges.value.hi));
  metadata.emplace_back("Software", "fieldray");
}

}  // namespace fieldray
