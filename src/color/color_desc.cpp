#include "fieldray/color/color_desc.h"

namespace fieldray {

ColorDesc::ColorDesc() {
  hue.property = Property::M;
  saturation.property = Property::D;
  value.property = Property::I;
}

}  // namespace fieldray
