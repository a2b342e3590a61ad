#include "fieldray/color/color_desc.h"

#include <nlohmann/json.hpp>

namespace fieldray {
namespace {

using nlohmann::json;

json channelToJson(const ChannelDesc& ch) {
  if (ch.source == ChannelDesc::Source::Constant) return {{"constant", ch.constant}};
  json out = {{"property", channelPropertyName(ch)},
              {"invert", ch.invert},
              {"scale", ch.logScale ? "log" : "linear"}};
  if (ch.rangeMode == ChannelDesc::RangeMode::Fixed) out["range"] = {ch.range.lo, ch.range.hi};
  if (ch.rangeMode == ChannelDesc::RangeMode::Percentile)
    out["percentile"] = {ch.range.lo, ch.range.hi};
  if (ch.exponent != 1) out["exponent"] = ch.exponent;
  if (ch.to.lo != 0 || ch.to.hi != 1) out["to"] = {ch.to.lo, ch.to.hi};
  return out;
}

}  // namespace

ColorDesc::ColorDesc() {
  hue.property = Property::M;
  saturation.property = Property::D;
  value.property = Property::I;
}

std::string channelPropertyName(const ChannelDesc& ch) {
  return ch.attribute.empty() ? propertyName(ch.property) : ch.attribute;
}

json colorToJson(const ColorDesc& c) {
  json out = {{"hue_degrees", {c.hueLow, c.hueHigh}},
              {"background", {c.background.x(), c.background.y(), c.background.z()}},
              {"legend", c.legend}};
  // An automatic look leaves out what it has still to choose (a resolved one gives it all).
  const bool automatic = c.look == ColorDesc::Look::Auto;
  if (automatic) out["look"] = "auto";
  if (!automatic || c.given.hue) out["hue"] = channelToJson(c.hue);
  if (!automatic || c.given.saturation) out["saturation"] = channelToJson(c.saturation);
  if (!automatic || c.given.value) out["value"] = channelToJson(c.value);
  if (!automatic || c.given.map) out["map"] = namedMapName(c.map);
  return out;
}

}  // namespace fieldray
