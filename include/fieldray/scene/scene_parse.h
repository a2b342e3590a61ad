// JSON → SceneDesc. Validates every value and names its JSON path on error; never opens a
// data file (docs/design.md §6: parse, build and render are separate steps).
#pragma once

#include <string>
#include <vector>

#include "fieldray/scene/json_reader.h"
#include "fieldray/scene/scene_desc.h"

namespace fieldray {

/// Reads and parses a JSON file; errors name `file`.
nlohmann::json readJsonFile(const std::string& file);

/// The deepest nesting of arrays and objects any JSON input may have.
constexpr int kMaxJsonDepth = 256;
/// InputError naming `file` when `text` nests deeper than kMaxJsonDepth: nlohmann-json
/// recurses once per level, and 10,000 levels overflow the stack.
void checkJsonNesting(const std::string& text, const std::string& file);

/// Applies one `--set KEY=VALUE` override: KEY is a dotted path (`model.tau`, `camera.eye`,
/// `bounds[0].mesh`), VALUE is JSON, or a plain string when it does not parse as JSON.
void applyOverride(nlohmann::json& scene, const std::string& assignment);

/// Parses a whole scene. `file` names it in errors and anchors relative paths.
SceneDesc parseScene(const nlohmann::json& scene, const std::string& file);

/// Parses a `color` block alone (also used by `fieldray color` on saved metadata).
ColorDesc parseColor(const JsonNode& node);

}  // namespace fieldray
