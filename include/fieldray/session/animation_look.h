// What an animation holds still from frame to frame (docs/design.md §5c): a framing camera's
// box and the colour mapping, each resolved once over the whole animation, so that a frame's
// colours and legend mean what the next frame's do and the picture does not jitter when τ, the
// range or the data is keyed. The way ParaView's "rescale over all timesteps" does it for
// colour ranges, here over the rendered properties (what the mapping reads).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>

#include "fieldray/color/color_desc.h"
#include "fieldray/math/geometry.h"
#include "fieldray/scene/scene_desc.h"

namespace fieldray {

class Session;
struct Rendering;

struct AnimationLook {
  /// The union of the sampled frames' framed boxes (fitted world): none for a placed camera.
  std::optional<std::pair<Vec3d, Vec3d>> box;
  /// The colour block resolved over the sampled frames' pooled properties, every range fixed:
  /// none when `animation.ranges` is "frame", the mode has no colour phase or a key drives
  /// the colour block.
  std::optional<ColorDesc> color;
  int sampledFrames = 0;
  int loads = 0;       ///< data loads the sampled frames needed
  double seconds = 0;  ///< the time resolving took
};

/// The frames the look is resolved over: all of them up to 32, else 32 evenly spaced (the
/// first and the last among them), whatever `--frames` renders, so a part re-rendered
/// matches the whole.
std::vector<int> lookSampleFrames(int frames);

/// Renders one sampled frame: its view (the box it framed) and, where the colour is pooled,
/// its image (empty where the caller does not colour: fieldray-mpi's ranks but the first).
using LookRenderFn = std::function<Rendering(const SceneDesc& frame)>;

/// Renders each sampled frame of `json`'s animation (`desc`) small (at most 128 pixels wide,
/// the frame's aspect kept) through `render`, last first (so frame 0's data stays loaded), and
/// resolves the look over them.
AnimationLook resolveAnimationLook(const LookRenderFn& render, const nlohmann::json& json,
                                   const SceneDesc& desc);
/// The same through session.render.
AnimationLook resolveAnimationLook(Session& session, const nlohmann::json& json,
                                   const SceneDesc& desc);

/// Frame `frame` (frameScene) with the look applied: the camera frames the box, the colour
/// block is the fixed one (also in its scene JSON, so the image's metadata re-colours alike).
SceneDesc applyAnimationLook(const AnimationLook& look, SceneDesc frame);

}  // namespace fieldray
