// Private to scene/: the parsers of the view keys' blocks (parse_view.cpp), which parseScene
// (scene_parse.cpp, with the data-bearing blocks) calls. Each names the JSON path of a bad value.
#pragma once

#include <vector>

#include "fieldray/scene/json_reader.h"
#include "fieldray/scene/scene_desc.h"

namespace fieldray::scene_blocks {

CameraDesc parseCamera(const JsonNode& node);
ImageDesc parseImage(const JsonNode& node);
/// `haveLights`: a phase function needs lights.
ModelDesc parseModel(const JsonNode& node, bool haveLights);
std::vector<LightDesc> parseLights(const JsonNode& node);
std::vector<ClipDesc> parseClips(const JsonNode& node);
ThresholdDesc parseThreshold(const JsonNode& node);
SliceDesc parseSlices(const JsonNode& node);
XrayDesc parseXray(const JsonNode& node);
AnimationDesc parseAnimation(const JsonNode& node);

}  // namespace fieldray::scene_blocks
