// The paper's second phase (docs/design.md §3): properties → HSV → RGB. Each of H, S, V is driven
// by one property (or a constant), normalised over the pixels with A > 0 by the property's min and
// max in the image, a fixed range, or percentiles. H = lerp(hueLow, hueHigh, x̂) (default 240° → 0°,
// blue low, red high), S = 1 − x̂ (depth as fog: near saturated, far grey), V = x̂; `invert` flips x̂
// first. Pixels with A = 0 get the background colour. With `color.map` (named_maps.h) the hue
// channel's x̂ picks the map's colour instead of a hue, which S and V then fade and scale; a
// channel's `scale: "log"` takes x̂ from log x.
#pragma once

#include <vector>

#include "fieldray/color/color_desc.h"
#include "fieldray/io/image/property_image.h"

namespace fieldray {

/// The property-value ranges actually used for H, S and V (written into image metadata).
struct ColorRanges {
  ValueRange hue, saturation, value;
};

/// The values of the property that drives `ch` (M … A, or an attribute's); std::logic_error
/// when the image lacks the attribute (views and the color command check it first).
const std::vector<float>& channelValues(const ChannelDesc& ch, const PropertyImage& image);

/// The values of the covered pixels (A > 0), in pixel order; only the positive ones when
/// `positiveOnly` (a log scale's).
std::vector<float> coveredValues(const std::vector<float>& values, const PropertyImage& image,
                                 bool positiveOnly = false);
/// The values of the pixels that show (A at least kShownShare of the image's largest A, as
/// framing counts them), in pixel order; the covered ones when fewer than 16 pixels show.
std::vector<float> shownValues(const std::vector<float>& values, const PropertyImage& image);
inline constexpr double kShownShare = 0.05;

/// One line per channel of `color` driven by a property whose range `ranges` no shown value
/// reaches: the channel then paints every pixel alike (a kelvin range on a cache whose
/// temperature runs 0–3 in its own units).
std::vector<std::string> flatChannelWarnings(const ColorDesc& color, const ColorRanges& ranges,
                                             const PropertyImage& image);

/// The nearest-rank percentile pct ∈ [0, 100] of sorted, non-empty values.
double nearestRankPercentile(const std::vector<float>& sorted, double pct);

/// A channel's x̂ (normalised, inverted on request) through its exponent and `to` range.
double shapedValue(const ChannelDesc& ch, double n);

ColorRanges resolveColorRanges(const ColorDesc& color, const PropertyImage& image);

/// Interleaved RGB in [0, 1], width × height × 3.
std::vector<float> applyColorMap(const ColorDesc& color, const ColorRanges& ranges,
                                 const PropertyImage& image);

/// HSV (h in degrees, s and v in [0, 1]) to RGB in [0, 1].
void hsvToRgb(double h, double s, double v, float rgb[3]);

/// A named map's colour at x ∈ [0, 1] in the roles of HSV's S and V: s fades it towards its
/// luminance, v scales it (s = v = 1: the map's own colour).
void mapToRgb(NamedMap map, double x, double s, double v, float rgb[3]);

}  // namespace fieldray
