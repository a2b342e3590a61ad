#include "fieldray/color/auto_look.h"

#include <algorithm>
#include <cmath>

#include "fieldray/color/color_map.h"
#include "fieldray/color/named_maps.h"

namespace fieldray {
namespace {

/// The covered values (color_map.h), sorted for percentiles.
std::vector<float> coveredSorted(const std::vector<float>& values, const PropertyImage& image,
                                 bool positive = false) {
  std::vector<float> covered = coveredValues(values, image, positive);
  std::sort(covered.begin(), covered.end());
  return covered;
}

ChannelDesc propertyChannel(Property p, double lo, double hi) {
  ChannelDesc ch;
  ch.source = ChannelDesc::Source::Property;
  ch.property = p;
  ch.rangeMode = ChannelDesc::RangeMode::Fixed;
  ch.range = {lo, hi};
  return ch;
}

/// Where the sequential map starts: 0.3 of the way up inferno is a purple of luminance 0.18,
/// not its black, so the thinnest covered parts keep a colour (0.25 left the head scan's
/// median luminance at 0.16, near the quick-look bar of 0.15).
constexpr double kSequentialStart = 0.3;

ChannelDesc autoHue(const PropertyImage& image, bool diverging) {
  const std::vector<float> m = coveredSorted(image.M, image);
  const double lo = nearestRankPercentile(m, 1), hi = nearestRankPercentile(m, 99);
  ChannelDesc ch = hi > lo ? propertyChannel(Property::M, lo, hi)
                           // A flat peak (a uniform fog) sits at the map's middle: no variation.
                           : propertyChannel(Property::M, lo - 1, lo + 1);
  ch.logScale = hi > lo && lo > 0 && hi / lo >= 1000;
  if (!diverging) ch.to = {kSequentialStart, 1};
  return ch;
}

ChannelDesc autoSaturation(const PropertyImage& image) {
  const std::vector<float> c = coveredSorted(image.C, image);
  const double lo = nearestRankPercentile(c, 1), hi = nearestRankPercentile(c, 99);
  ChannelDesc ch = propertyChannel(Property::C, lo, hi > lo ? hi : lo + 1);
  ch.to = {0, 0.5};  // S = 1 − x̂: from full saturation near to half far
  return ch;
}

ChannelDesc autoValue(const PropertyImage& image) {
  const std::vector<float> v = coveredSorted(image.I, image, true);
  if (v.empty()) return propertyChannel(Property::I, 0, 1);
  const double hi = nearestRankPercentile(v, 99.5);
  // The median of what shows: pixels at 5 % of the top or more (as framing counts them), so a
  // scan's faint floor of noise around the subject does not set the exponent and get lifted
  // into a haze over the whole frame.
  const auto shown = std::lower_bound(v.begin(), v.end(), float(0.05 * hi));
  const double median =
      shown == v.end() ? 0 : double(shown[std::distance(shown, v.end()) / 2]) / hi;
  ChannelDesc ch = propertyChannel(Property::I, 0, hi);
  if (median > 0 && median < 0.5) ch.exponent = std::max(0.25, std::log(0.5) / std::log(median));
  // Two significant digits: the look is a choice, and its metadata should read as one.
  ch.exponent = std::round(ch.exponent * 100) / 100;
  return ch;
}

}  // namespace

bool signedField(const LegendUnits& units) {
  return !units.transfer && units.fieldLo < 0 && units.fieldHi > 0;
}

ColorDesc resolveLook(const ColorDesc& color, const PropertyImage& image,
                      const LegendUnits& units) {
  if (color.look != ColorDesc::Look::Auto) return color;
  ColorDesc c = color;
  // A map the scene gives decides which kind it is; the hue's start follows it.
  const NamedMap map = c.given.map          ? c.map
                       : signedField(units) ? NamedMap::Coolwarm
                                            : NamedMap::Inferno;
  const bool diverging = !isSequential(map);
  const bool covered = std::any_of(image.A.begin(), image.A.end(), [](float a) { return a > 0; });
  if (covered) {
    if (!c.given.hue) c.hue = autoHue(image, diverging);
    if (!c.given.saturation) c.saturation = autoSaturation(image);
    if (!c.given.value) c.value = autoValue(image);
  }  // else nothing to choose from: the paper's channels
  c.map = map;
  c.given = {true, true, true, true};
  return c;
}

}  // namespace fieldray
