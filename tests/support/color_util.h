// A colour block given as JSON, parsed as a scene's `color` key is (errors name test.json).
#pragma once

#include <nlohmann/json.hpp>

#include "fieldray/scene/json_reader.h"
#include "fieldray/scene/scene_parse.h"

namespace fieldray::test {

inline ColorDesc color(const nlohmann::json& block) {
  const nlohmann::json doc = {{"color", block}};
  return parseColor(JsonNode(doc["color"], "color", "test.json"));
}

}  // namespace fieldray::test
