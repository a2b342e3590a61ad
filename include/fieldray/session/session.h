// A session: what every front end (the CLI, Python, the viewer, fieldray-mpi) does between
// its own option parsing and its own output (docs/design.md §5b). It opens a scene — a scene
// file, a bare data file (the quick look), a scene given as JSON, or a field given in memory —
// applies overrides and shorthands, keeps the loaded data across renders (one cache: a
// render reloads only when a data-bearing key changes), renders views and says what a user
// should be told (the warnings). So the same data file gives the same picture and the same
// warnings whichever door it comes in by.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fieldray/scene/scene_data.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/trace/render.h"

namespace fieldray {

/// The command line's shorthands: `--size WxH` (image.width, image.height), `--view V`
/// (camera.view, replacing a placed camera) and `--zoom Z` (camera.zoom).
struct Shorthands {
  std::string size, view, zoom;
};

/// What one render made, and what to tell the user about it.
struct Rendering {
  RenderedImage image;
  View view;  ///< the view it rendered (the camera as framed, the box it framed)
  Mode mode = Mode::Emitter;
  /// A new load's warnings (none when the data was reused), the view's, and an empty image's.
  std::vector<std::string> warnings;
  bool loaded = false;  ///< this render opened the data files
  /// RenderOutput::Properties of an automatic look: the look chosen from the properties
  /// (otherwise the image's fieldray:color metadata carries it).
  std::optional<ColorDesc> look;
  double loadSeconds = 0, renderSeconds = 0;
  RenderStats stats;
};

/// What Session::render makes. `Image`: the finished image, as `fieldray render` writes it.
/// `Properties`: for a front end that colours on its own (the viewer's page, on its GPU), an
/// emitter's or x-ray's property channels only (M … A, surfaces, attributes; no colour phase);
/// threshold and slice images are shaded as they are traced and come whole either way.
enum class RenderOutput { Image, Properties };

/// Called with the view about to be rendered; throws to refuse it (the viewer's work bound).
using ViewCheck = std::function<void(const SceneData&, const View&)>;

class Session {
 public:
  /// Loads the data a rank (or another caller) wants instead of the whole field.
  using Loader = std::function<std::shared_ptr<const SceneData>(const SceneDesc&)>;

  /// `path` is a scene file (`.json`) or a data file the formats table knows (the quick look:
  /// the field by its extension, a framing camera, every other key at its default).
  static std::unique_ptr<Session> open(const std::string& path);
  /// A scene given as JSON; `file` names it in errors and anchors its relative paths.
  static std::unique_ptr<Session> fromJson(nlohmann::json scene, std::string file);
  /// A scene whose field is given in memory (arrays): its `field` block describes the field
  /// and only its view keys (range, transfer) may change. `attributes`: one field per entry
  /// of the block's `attributes`, in order (docs/design.md §1b).
  static std::unique_ptr<Session> fromField(nlohmann::json scene, std::string file, Field field,
                                            std::vector<Field> attributes = {});

  /// The scene of a quick look at a data file (what open() makes of one).
  static nlohmann::json quickLookScene(const std::string& dataFile);

  const nlohmann::json& scene() const { return scene_; }
  const std::string& file() const { return file_; }
  bool isQuickLook() const { return quickLook_; }
  bool hasGivenField() const { return given_ != nullptr; }
  const Field* givenField() const { return given_.get(); }

  /// The scene with a merge patch (RFC 7386), then the shorthands, then `--set` assignments
  /// applied; errors name file().
  nlohmann::json withOverrides(const nlohmann::json& patch,
                               const std::vector<std::string>& assignments = {},
                               const Shorthands& shorthands = {}) const;
  /// Parses a scene of this session (errors name file()).
  SceneDesc parse(const nlohmann::json& scene) const { return parseScene(scene, file_); }

  /// The data of `desc`: the last load while its data key is unchanged, else a new one (by
  /// `load` when given). Safe to call from several threads. A new load's warnings are
  /// appended to `warnings`.
  std::shared_ptr<const SceneData> data(const SceneDesc& desc,
                                        std::vector<std::string>* warnings = nullptr,
                                        bool* loaded = nullptr, const Loader& load = {});

  /// The view of `desc` as render() makes it: data loaded or reused, the camera framed (by
  /// opacity looks that report to `progress` too). A new load's warnings go to `warnings`.
  View view(const SceneDesc& desc, const ProgressFn& progress = {},
            std::vector<std::string>* warnings = nullptr, bool* loaded = nullptr);

  /// One image of `desc`: its data loaded or reused, its view made (and shown to `check`),
  /// rendered. `progress` is called after every ray from every worker (it may throw to stop
  /// the render, and must be cheap: a clock read, an atomic).
  Rendering render(const SceneDesc& desc, const ProgressFn& progress = {},
                   RenderOutput output = RenderOutput::Image, const ViewCheck& check = {});

 private:
  Session() = default;
  nlohmann::json scene_;
  std::string file_;
  bool quickLook_ = false;
  std::shared_ptr<const Field> given_;  ///< arrays: copied into each load
  std::shared_ptr<const std::vector<Field>> givenAttributes_;
  std::mutex mutex_;
  std::shared_ptr<const SceneData> data_;
};

/// `scene` as rendered into `rendering`, every default choice spelled out (what --save-scene
/// writes, so a user edits what was chosen): the camera as placed (eye, target, up, fov,
/// height, zoom, projection), the image size, the model's τ, γ and step, the field's range
/// (unless a transfer function), and the colour block the image used (its fieldray:color).
nlohmann::json effectiveScene(nlohmann::json scene, const Rendering& rendering);

/// The warning for an emitter or x-ray image in which no pixel sees any density (A = 0
/// everywhere), or "" when some pixel does.
std::string emptyImageWarning(const SceneDesc& desc, const RenderedImage& image);

}  // namespace fieldray
