#include "fieldray/model/mode_desc.h"
#include "fieldray/model/model_desc.h"

namespace fieldray {

const char* propertyName(Property p) {
  switch (p) {
    case Property::M:
      return "M";
    case Property::D:
      return "D";
    case Property::I:
      return "I";
    case Property::C:
      return "C";
    case Property::A:
      return "A";
  }
  return "?";
}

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
