#include "fieldray/model/mode_desc.h"
#include "fieldray/model/model_desc.h"
#include "fieldray/model/properties.h"

namespace fieldray {

const char* propertyName(Property p) { return propertyInfo(p).name; }

const char* modeName(Mode mode) {
  switch (mode) {
    case Mode::Threshold:
      return "threshold";
    case Mode::Slice:
      return "slice";
    case Mode::Xray:
      return "xray";
    case Mode::Emitter:
      break;
  }
  return "emitter";
}

}  // namespace fieldray
