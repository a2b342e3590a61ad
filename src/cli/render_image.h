// One rendered image in any mode, before it is written: colour, the mode's float channels and
// metadata. Shared by `render` (one scene or its frames) and `sweep` (a contact sheet).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "fieldray/image_io.h"
#include "fieldray/scene_desc.h"

namespace fieldray::cli {

struct RenderedImage {
  int width = 0, height = 0;
  std::vector<float> rgb;                                            ///< interleaved
  std::vector<std::pair<std::string, std::vector<float>>> channels;  ///< written to .exr
  ImageMetadata metadata;
};

RenderedImage renderImage(const SceneDesc& desc, const RenderOptions& options);
void writeRendered(const RenderedImage& image, const std::vector<std::string>& outputs);

/// A scene file with `--set` overrides applied; errors name the file.
nlohmann::json readSceneWithOverrides(const std::string& file,
                                      const std::vector<std::string>& overrides);

}  // namespace fieldray::cli
