// What `fieldray view` serves (docs/design.md §11), apart from HTTP: a scene loaded once (or a
// saved property image), and the views a browser asks for. A request carries a merge patch
// (RFC 7386) against the scene as opened; only view keys may appear in it (the browser never
// names a file), and the patched scene goes through the CLI's own parser, so a view here is
// exactly the view `fieldray render` makes of the exported scene.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fieldray/scene/scene_data.h"
#include "fieldray/session/recolor.h"
#include "fieldray/session/session.h"
#include "fieldray/util/temp_files.h"

namespace fieldray {

/// A render stopped because its `cancelled` predicate answered true (a newer request, a
/// client that left, the server stopping).
struct RenderCancelled {};

/// One frame for the page: a JSON header and float32 channels, planar, row-major, y down.
struct ViewFrame {
  nlohmann::json header;  ///< width, height, channels (names, in order), mode, camera, units
  std::vector<const std::vector<float>*> channels;
  std::vector<std::vector<float>> owned;  ///< storage behind `channels`
  /// The wire format, lossless: "FRF1", u32 header length (little endian), the header's JSON
  /// padded with spaces to a multiple of 4 bytes; then a mask of the pixels where any of
  /// M, D, I, C, A is not 0 (one bit per pixel, least significant first, padded to 4 bytes);
  /// then per channel its floats: only the masked pixels' for the property channels
  /// (header "sparse"), every pixel's for the others. Most of a typical image sees no
  /// density, so this sends a fraction of the bytes.
  std::string encode() const;
};

class ViewSession {
 public:
  /// The scene of a session (a scene file, a bare data file, …), its data loaded now.
  static std::unique_ptr<ViewSession> open(std::unique_ptr<Session> session);
  /// A scene given as JSON (`file` names it and anchors its paths), loaded now.
  static std::unique_ptr<ViewSession> openScene(const nlohmann::json& scene,
                                                const std::string& file);
  /// A property image written by a render: colour only, no camera or model.
  static std::unique_ptr<ViewSession> openProperties(const std::string& exrFile);

  /// What the page needs to start: kind ("scene" | "properties"), the scene as opened, its
  /// resolved camera and colour block, the field's range and extent, the colour maps' tables.
  nlohmann::json info() const;

  /// The opened scene with `patch` applied; refuses patches that touch anything but view
  /// keys (InputError naming the key), and scenes the parser refuses.
  nlohmann::json patchedScene(const nlohmann::json& patch) const;

  /// The scene to save: patchedScene with its data files made absolute and no `output`, so
  /// `fieldray render saved.json -o F` reproduces the view from any folder.
  nlohmann::json exportScene(const nlohmann::json& patch) const;

  /// The frame of the view `patch` asks for. `cancelled` is polled per tile; when it turns
  /// true the render stops with RenderCancelled. A view that asks for more work than one
  /// request may (pixels × samples, lights, knots) is an InputError.
  ViewFrame render(const nlohmann::json& patch, const std::function<bool()>& cancelled = {}) const;

  /// The bytes of the image `fieldray render` writes for this view: format "png" or "exr";
  /// written into the session's private folder, read back and removed.
  std::string exportImage(const nlohmann::json& patch, const std::string& format,
                          const std::function<bool()>& cancelled = {}) const;

  bool propertiesOnly() const { return saved_ != nullptr; }
  const std::string& file() const { return file_; }

 private:
  ViewSession() = default;
  nlohmann::json scene_;  ///< as opened
  std::string file_;
  /// Scenes: the one door every front end goes through (docs/design.md §5b): the override
  /// merge, the data (loaded once: a patch never changes a data key), the renders, warnings.
  std::unique_ptr<Session> session_;
  std::vector<std::string> loadWarnings_;   ///< the load's, sent with every frame
  std::unique_ptr<SavedProperties> saved_;  ///< property sessions
  PrivateFolder exportFolder_;              ///< mode 0700, removed with the session
  mutable std::atomic<unsigned long> exports_{0};
};

}  // namespace fieldray
