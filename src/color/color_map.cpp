#include "fieldray/color/color_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fieldray {
namespace {

ValueRange resolveChannel(const ChannelDesc& ch, const PropertyImage& image) {
  if (ch.source == ChannelDesc::Source::Constant) return {ch.constant, ch.constant};
  if (ch.rangeMode == ChannelDesc::RangeMode::Fixed) return ch.range;
  std::vector<float> covered = coveredValues(channelValues(ch, image), image, ch.logScale);
  if (covered.empty()) return {ch.logScale ? 1.0 : 0.0, ch.logScale ? 10.0 : 1.0};
  if (ch.rangeMode == ChannelDesc::RangeMode::Image) {
    const auto [mn, mx] = std::minmax_element(covered.begin(), covered.end());
    return {*mn, *mx};
  }
  // Nearest-rank percentiles (of the positive values on a log scale).
  std::sort(covered.begin(), covered.end());
  return {nearestRankPercentile(covered, ch.range.lo), nearestRankPercentile(covered, ch.range.hi)};
}

/// x̂ of docs/design.md §3: the value normalised to [0, 1] by the channel's range, inverted on
/// request.
double normalized(const ChannelDesc& ch, const ValueRange& r, double x) {
  double n;
  if (ch.logScale) {
    // log x between log lo and log hi; the range is positive (parse and resolveChannel).
    n = r.hi > r.lo ? (x > 0 ? std::log(x / r.lo) / std::log(r.hi / r.lo) : 0)
                    : (x >= r.lo ? 1 : 0);
    n = n > 0 ? (n < 1 ? n : 1) : 0;
  } else if (r.hi > r.lo) {
    n = (x - r.lo) / (r.hi - r.lo);
    n = n > 0 ? (n < 1 ? n : 1) : 0;
  } else {
    n = x >= r.lo ? 1 : 0;  // a flat image: every covered pixel sits at the top
  }
  return shapedValue(ch, ch.invert ? 1 - n : n);
}

}  // namespace

std::vector<float> shownValues(const std::vector<float>& values, const PropertyImage& image) {
  const float top = image.A.empty() ? 0.0f : *std::max_element(image.A.begin(), image.A.end());
  std::vector<float> shown;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (image.A[i] > 0 && image.A[i] >= float(kShownShare) * top) shown.push_back(values[i]);
  return shown.size() >= 16 ? shown : coveredValues(values, image);
}

std::vector<std::string> flatChannelWarnings(const ColorDesc& color, const ColorRanges& ranges,
                                             const PropertyImage& image) {
  std::vector<std::string> out;
  const std::pair<const char*, const ChannelDesc*> channels[] = {
      {"hue", &color.hue}, {"saturation", &color.saturation}, {"value", &color.value}};
  const ValueRange* used[] = {&ranges.hue, &ranges.saturation, &ranges.value};
  for (int c = 0; c < 3; ++c) {
    const ChannelDesc& ch = *channels[c].second;
    if (ch.source != ChannelDesc::Source::Property || ch.rangeMode != ChannelDesc::RangeMode::Fixed)
      continue;
    if (!ch.attribute.empty() && !image.attributeProperty(ch.attribute)) continue;
    const std::vector<float> shown = shownValues(channelValues(ch, image), image);
    if (shown.empty()) continue;
    const auto [lo, hi] = std::minmax_element(shown.begin(), shown.end());
    const ValueRange& r = *used[c];
    if (*hi < r.lo || *lo > r.hi) {
      std::ostringstream line;
      line << "color." << channels[c].first << ": every visible " << channelPropertyName(ch) << " ("
           << *lo << " … " << *hi << ") lies " << (*hi < r.lo ? "below" : "above") << " its range ["
           << r.lo << ", " << r.hi
           << "], so the channel is flat over the picture (compare the range with the data's, "
              "e.g. fieldray info)";
      out.push_back(line.str());
    }
  }
  return out;
}

std::vector<float> coveredValues(const std::vector<float>& values, const PropertyImage& image,
                                 bool positiveOnly) {
  std::vector<float> covered;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (image.A[i] > 0 && (!positiveOnly || values[i] > 0)) covered.push_back(values[i]);
  return covered;
}

double nearestRankPercentile(const std::vector<float>& sorted, double pct) {
  return sorted[std::size_t(std::lround(pct / 100 * double(sorted.size() - 1)))];
}

double shapedValue(const ChannelDesc& ch, double n) {
  if (ch.exponent != 1) n = std::pow(n, ch.exponent);
  return ch.to.lo + n * (ch.to.hi - ch.to.lo);
}

const std::vector<float>& channelValues(const ChannelDesc& ch, const PropertyImage& image) {
  if (ch.attribute.empty()) return image.channel(ch.property);
  if (const std::vector<float>* values = image.attributeProperty(ch.attribute)) return *values;
  throw std::logic_error("the image has no attribute property " + ch.attribute);
}

void hsvToRgb(double h, double s, double v, float rgb[3]) {
  // Written out: OpenImageIO offers colour-space conversions through OCIO, not HSV.
  h = std::fmod(h, 360.0);
  if (h < 0) h += 360;
  const double c = v * s, hp = h / 60, x = c * (1 - std::abs(std::fmod(hp, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (int(hp)) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  rgb[0] = float(r + m);
  rgb[1] = float(g + m);
  rgb[2] = float(b + m);
}

void mapToRgb(NamedMap map, double x, double s, double v, float rgb[3]) {
  float base[3];
  sampleNamedMap(map, x, base);
  // Saturation fades the colour towards its own luminance (Rec. 709 weights), as HSV's S
  // fades a hue towards grey; value scales it, as HSV's V does.
  const double grey = 0.2126 * base[0] + 0.7152 * base[1] + 0.0722 * base[2];
  for (int c = 0; c < 3; ++c) rgb[c] = float(v * (grey + s * (base[c] - grey)));
}

ColorRanges resolveColorRanges(const ColorDesc& color, const PropertyImage& image) {
  return {resolveChannel(color.hue, image), resolveChannel(color.saturation, image),
          resolveChannel(color.value, image)};
}

std::vector<float> applyColorMap(const ColorDesc& color, const ColorRanges& ranges,
                                 const PropertyImage& image) {
  std::vector<float> rgb(image.pixelCount() * 3);
  auto valuesOf = [&](const ChannelDesc& ch) {
    return ch.source == ChannelDesc::Source::Constant ? nullptr : &channelValues(ch, image);
  };
  const std::vector<float>* const hueValues = valuesOf(color.hue);
  const std::vector<float>* const saturationValues = valuesOf(color.saturation);
  const std::vector<float>* const valueValues = valuesOf(color.value);
  auto channelValue = [&](const ChannelDesc& ch, const ValueRange& r, std::size_t i) {
    const std::vector<float>& values = &ch == &color.hue          ? *hueValues
                                       : &ch == &color.saturation ? *saturationValues
                                                                  : *valueValues;
    return normalized(ch, r, values[i]);
  };
  const auto colourCovered = [&](std::size_t i, float* out) {
    const double s = color.saturation.source == ChannelDesc::Source::Constant
                         ? color.saturation.constant
                         : 1 - channelValue(color.saturation, ranges.saturation, i);
    const double v = color.value.source == ChannelDesc::Source::Constant
                         ? color.value.constant
                         : channelValue(color.value, ranges.value, i);
    if (color.map == NamedMap::Hsv) {
      const double h = color.hue.source == ChannelDesc::Source::Constant
                           ? color.hue.constant
                           : color.hueLow + (color.hueHigh - color.hueLow) *
                                                channelValue(color.hue, ranges.hue, i);
      hsvToRgb(h, s, v, out);
    } else {
      const double x = color.hue.source == ChannelDesc::Source::Constant
                           ? color.hue.constant / 360
                           : channelValue(color.hue, ranges.hue, i);
      mapToRgb(color.map, x, s, v, out);
    }
  };
  // Each pixel on its own, so the image is the same on any number of threads.
  const auto colourPixel = [&](std::size_t i) {
    float* out = &rgb[3 * i];
    if (image.A[i] > 0)
      colourCovered(i, out);
    else
      for (int c = 0; c < 3; ++c) out[c] = float(color.background[c]);
    if (image.hasSurfaces()) {
      const float keep = image.A[i] > 0 ? image.surfaceW[i] : image.surfaceT[i];
      const float surface[3] = {image.surfaceR[i], image.surfaceG[i], image.surfaceB[i]};
      for (int c = 0; c < 3; ++c) out[c] = out[c] * keep + surface[c];
    }
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, image.pixelCount(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i < r.end(); ++i) colourPixel(i);
                    });
  return rgb;
}

}  // namespace fieldray
