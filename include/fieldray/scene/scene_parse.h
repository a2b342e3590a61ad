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

/// Follows JSON text a character at a time: whether it is inside a string, and how deep in
/// arrays and objects it is (for checks made before nlohmann-json parses anything).
class JsonScanner {
 public:
  /// Takes the next character; true when it is structural (outside every string).
  bool next(char c) {
    if (inString_) {
      if (escaped_)
        escaped_ = false;
      else if (c == '\\')
        escaped_ = true;
      else if (c == '"')
        inString_ = false;
      return false;
    }
    if (c == '"') inString_ = true;
    if (c == '[' || c == '{') ++depth_;
    if (c == ']' || c == '}') --depth_;
    return c != '"';
  }
  int depth() const { return depth_; }
  bool balanced() const { return depth_ == 0 && !inString_; }

 private:
  int depth_ = 0;
  bool inString_ = false, escaped_ = false;
};

/// The deepest nesting of arrays and objects any JSON input may have.
constexpr int kMaxJsonDepth = 256;
/// InputError naming `file` when `text` nests deeper than kMaxJsonDepth: nlohmann-json
/// recurses once per level, and 10,000 levels overflow the stack.
void checkJsonNesting(const std::string& text, const std::string& file);

/// Applies one `--set KEY=VALUE` override: KEY is a dotted path (`model.tau`, `camera.eye`,
/// `bounds[0].mesh`), VALUE is JSON, or a plain string when it does not parse as JSON.
void applyOverride(nlohmann::json& scene, const std::string& assignment);

/// The scene's `color` block as an object that keys can be set on without changing its look
/// (docs/design.md §3): none becomes {"look": "auto"}, a look's name {"look": NAME}.
void colorBlockAsObject(nlohmann::json& scene);

/// Parses a whole scene. `file` names it in errors and anchors relative paths.
SceneDesc parseScene(const nlohmann::json& scene, const std::string& file);

/// A camera as a placed `camera` block (the inverse of its parsing): projection, eye, target,
/// up, fov, height and zoom, each spelled out.
nlohmann::json placedCameraJson(const CameraDesc& camera);
/// A point or vector as the scene writes it: [x, y, z].
nlohmann::json vec3Json(const Vec3d& v);

/// Parses a `color` block alone (also used by `fieldray color` on saved metadata).
ColorDesc parseColor(const JsonNode& node);

}  // namespace fieldray
