#include "fieldray/color/color_desc.h"

namespace fieldray {

ColorDesc::ColorDesc() {
  hue.property = Property::M;
  saturation.property = Property::D;
  value.property = Property::I;
}

std::string channelPropertyName(const ChannelDesc& ch) {
  return ch.attribute.empty() ? propertyName(ch.property) : ch.attribute;
}

}  // namespace fieldray
