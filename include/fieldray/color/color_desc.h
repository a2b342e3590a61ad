// The colour block as a scene gives it (docs/design.md §3): which property (or constant)
// drives hue, saturation and value, over which range, through which map.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "fieldray/color/named_maps.h"
#include "fieldray/math/geometry.h"
#include "fieldray/model/model_desc.h"

namespace fieldray {

struct ChannelDesc {
  enum class Source { Property, Constant };
  enum class RangeMode { Image, Fixed, Percentile };
  Source source = Source::Property;
  Property property = Property::M;
  /// An attribute's property, "name.peak" or "name.mean" (docs/design.md §1b), which then
  /// drives the channel instead of `property`; empty: `property` does.
  std::string attribute;
  double constant = 0;  ///< hue in degrees, saturation and value in [0, 1]
  RangeMode rangeMode = RangeMode::Image;
  ValueRange range;  ///< Fixed: property values; Percentile: percentiles in [0, 100]
  bool invert = false;
  bool logScale = false;  ///< x̂ from log x over the range (values <= 0 map to 0)
  /// Then x̂ ← x̂^exponent (below 1 lifts the low end), then x̂ ← to.lo + x̂ (to.hi − to.lo):
  /// the part of the channel's scale it may use (a saturation that never fades to grey).
  double exponent = 1;
  ValueRange to{0, 1};
};

/// The name of the property that drives a channel: M … A or an attribute's.
std::string channelPropertyName(const ChannelDesc& ch);

struct ColorDesc {
  /// Paper: channels the block does not give are the paper's (H ← M, S ← D, V ← I over the
  /// image's range, the hue ramp). Auto: they are chosen from the rendered properties
  /// (color/auto_look.h), the look of a scene without a colour block and of a quick look.
  enum class Look { Paper, Auto };
  Look look = Look::Paper;
  /// Which keys the scene gave (an automatic look chooses only the others).
  struct Given {
    bool hue = false, saturation = false, value = false, map = false;
  } given;
  ChannelDesc hue, saturation, value;
  NamedMap map = NamedMap::Hsv;      ///< the hue channel's colours: the hue ramp, or a table
  double hueLow = 240, hueHigh = 0;  ///< degrees for normalised 0 and 1
  Vec3d background{0, 0, 0};
  bool legend = false;  ///< draw a hue scale with the hue property's range on the image
  ColorDesc();
};

/// A colour block in the scene file's own keys with every value spelled out (a resolved
/// look, the viewer's editor, image metadata): parsing it gives `c` back.
nlohmann::json colorToJson(const ColorDesc& c);

}  // namespace fieldray
