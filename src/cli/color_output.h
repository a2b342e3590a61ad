// `fieldray color`: a saved property image re-mapped into colour and written (the colour
// phase itself is the library's colorize.h, shared with every render).
#pragma once

#include <string>
#include <vector>

#include "fieldray/io/image/image_io.h"
#include "fieldray/scene/scene_desc.h"

namespace fieldray::cli {

void writeColored(const std::vector<std::string>& outputs, const PropertyImage& properties,
                  const SceneDesc& desc, ImageMetadata metadata);

}  // namespace fieldray::cli
