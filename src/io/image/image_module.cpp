// Opening the image module (image_codec.h says why it is a module).
#include "fieldray/io/image/image_codec.h"
#include "fieldray/util/plugin_module.h"

namespace fieldray {

const ImageCodec& imageCodec() {
  return pluginModule<ImageCodec>(kImageModuleFile, kImageCodecEntry);
}

}  // namespace fieldray
