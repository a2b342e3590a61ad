// One rendered image of a scene description, through a cache of the loaded data, so the
// frames of an animation and the tiles of a sweep load their data once (and again only when
// a data-bearing key changes). Shared by `render` and `sweep`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "fieldray/scene/scene_data.h"
#include "fieldray/trace/render.h"

namespace fieldray::cli {

/// Loads (or reuses) the data of desc, renders its view; warnings and --stats on stderr.
RenderedImage renderImage(const SceneDesc& desc, const RenderOptions& options,
                          SceneDataCache& cache);

/// A scene file with `--set` overrides applied; errors name the file.
nlohmann::json readSceneWithOverrides(const std::string& file,
                                      const std::vector<std::string>& overrides);

/// The scene of a quick look at a field file: the field by its extension, a framing camera,
/// everything else at its defaults (`fieldray render FILE`, `fieldray view FILE`).
nlohmann::json quickLookScene(const std::string& file);

}  // namespace fieldray::cli
