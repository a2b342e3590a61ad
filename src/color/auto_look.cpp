#include "fieldray/color/auto_look.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "fieldray/color/color_map.h"
#include "fieldray/color/named_maps.h"

namespace fieldray {
namespace {

/// nearestRankPercentile (color_map.h) of `values` as if sorted, found by selection, which
/// is linear where a sort is not: the three sorts of a 512² look were ~10 ms of one core.
/// Reorders `values`; 0 when empty. (Empty although A showed coverage: a denormal A is > 0 on
/// one thread and 0 on a TBB worker that flushes denormals, as Embree's threads do.)
double selectedPercentile(std::vector<float>& values, double pct) {
  if (values.empty()) return 0;
  const auto rank = values.begin() + std::lround(pct / 100 * double(values.size() - 1));
  std::nth_element(values.begin(), rank, values.end());
  return *rank;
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

/// `zero`: the M of a raw value of 0 when the field has both signs (a diverging map's neutral
/// belongs there), else none.
ChannelDesc autoHue(const PropertyImage& image, bool diverging, std::optional<double> zero) {
  // Over every covered pixel: a hue from the shown ones only (A ≥ 5 % of its largest) clamps
  // the faint fringe, most of a quick look's pixels, to the map's darkest colour (it took the
  // blobs' median luminance from 0.48 to 0.13, FirstPicture.AFieldOfOurOwnIsOneAUserKeeps).
  std::vector<float> m = coveredValues(image.M, image);
  double lo = selectedPercentile(m, 1), hi = selectedPercentile(m, 99);
  if (diverging && zero) {
    // Symmetric about zero, so the neutral colour means 0 and blue and red mean the same
    // magnitude of either sign.
    const double half = std::max(std::abs(lo - *zero), std::abs(hi - *zero));
    lo = *zero - half, hi = *zero + half;
  }
  bool logScale = !diverging && hi > lo && lo > 0 && hi / lo >= 1000;
  if (logScale) {
    // Decades of peak values: the covered pixels' 1st percentile is a ray grazing the edge
    // (smoke's 5.6e-6 against a peak of 0.8), and a log scale from there spends most of the
    // map on what no pixel shows, so the plume came out one colour. The scale starts at what
    // the shown pixels reach instead; the faint fringe below it takes the map's start, which
    // is a colour (kSequentialStart), and its value channel keeps it faint.
    std::vector<float> shown = shownValues(image.M, image);
    const double shownLo = selectedPercentile(shown, 1);
    if (shownLo > lo && shownLo < hi) lo = shownLo;
    logScale = hi / lo >= 10;  // under a decade a linear scale shows more
  }
  ChannelDesc ch = hi > lo ? propertyChannel(Property::M, lo, hi)
                           // A flat peak (a uniform fog) sits at the map's middle: no variation.
                           : propertyChannel(Property::M, lo - 1, lo + 1);
  ch.logScale = logScale;
  if (!diverging) ch.to = {kSequentialStart, 1};
  return ch;
}

ChannelDesc autoSaturation(const PropertyImage& image) {
  std::vector<float> c = coveredValues(image.C, image);
  const double lo = selectedPercentile(c, 1), hi = selectedPercentile(c, 99);
  ChannelDesc ch = propertyChannel(Property::C, lo, hi > lo ? hi : lo + 1);
  ch.to = {0, 0.5};  // S = 1 − x̂: from full saturation near to half far
  return ch;
}

ChannelDesc autoValue(const PropertyImage& image) {
  std::vector<float> v = coveredValues(image.I, image, true);
  if (v.empty()) return propertyChannel(Property::I, 0, 1);
  const double hi = selectedPercentile(v, 99.5);
  // The median of what shows: pixels at 5 % of the top or more (as framing counts them), so a
  // scan's faint floor of noise around the subject does not set the exponent and get lifted
  // into a haze over the whole frame. In sorted order: the middle one of those at or above
  // the cut.
  const float cut = float(0.05 * hi);
  const auto shown = std::partition(v.begin(), v.end(), [&](float x) { return x < cut; });
  double median = 0;
  if (shown != v.end()) {
    const auto middle = shown + std::distance(shown, v.end()) / 2;
    std::nth_element(shown, middle, v.end());
    median = double(*middle) / hi;
  }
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
  // M is ρ-normalised raw value: a raw 0 is at −lo / (hi − lo).
  std::optional<double> zero;
  if (signedField(units)) zero = -units.fieldLo / (units.fieldHi - units.fieldLo);
  const bool covered = std::any_of(image.A.begin(), image.A.end(), [](float a) { return a > 0; });
  if (covered) {  // three independent choices, each from its own copy of a property
    tbb::parallel_invoke(
        [&] {
          if (!c.given.hue) c.hue = autoHue(image, diverging, zero);
        },
        [&] {
          if (!c.given.saturation) c.saturation = autoSaturation(image);
        },
        [&] {
          if (!c.given.value) c.value = autoValue(image);
        });
  }  // else nothing to choose from: the paper's channels
  c.map = map;
  c.given = {true, true, true, true};
  return c;
}

}  // namespace fieldray
