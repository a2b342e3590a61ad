// The colour phase shared by `render` and `color`: resolve ranges, map, write every output
// with the same metadata, so both commands produce identical pixels for the same mapping.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "fieldray/image_io.h"
#include "fieldray/scene_desc.h"

namespace fieldray::cli {

void writeColored(const std::vector<std::string>& outputs, const PropertyImage& properties,
                  const ColorDesc& color, const nlohmann::json& scene, ImageMetadata metadata);

}  // namespace fieldray::cli
