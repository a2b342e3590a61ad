// Making a view of loaded data (docs/design.md §5): the View (trace/render_inputs.h) of a
// scene's view keys — camera, image size, model, mode, lights, clip planes, colour,
// threshold, slices — resolved against the loaded data's fitted world. Cheap; one per image.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "fieldray/scene/scene_data.h"
#include "fieldray/trace/render_inputs.h"

namespace fieldray {

/// Finds where a view's emitter is visible, shrinking [lo, hi] (the extent, fitted world) to it.
using VisibleBoxFn = std::function<void(const View& view, Vec3d& lo, Vec3d& hi)>;

/// The view keys of desc resolved against data (which must be loaded from desc's data keys).
/// A framing camera of the emitter's modes frames where the emitter is visible (visibleBox, or
/// `visible` for a caller that holds only part of the data: fieldray-mpi), unless
/// `camera.frame` is "extent".
View makeView(const SceneData& data, const SceneDesc& desc, const VisibleBoxFn& visible = {});

/// Where the view's emitter is visible: three orthographic looks along the axes of n² pixels,
/// n = √(width · height / 3) within [4, kVisibilityLookSize] (visibilityLooks: the looks cost
/// about one render of the image at most), each bounding the two axes across it where a
/// pixel's A reaches 5 % of the look's largest A; each axis keeps the tighter of its two
/// bounds, grown by a pixel (boxFromLooks). The looks use the view's model, range, transfer
/// and clips, so what is framed is what the picture shows: a Gaussian's tails and a scan's
/// faint floor are not. [lo, hi] is unchanged when nothing is visible. `progress` is called
/// with 0 per tile of the looks (so an interrupt stops them too).
void visibleBox(const SceneData& data, const View& view, Vec3d& lo, Vec3d& hi,
                const ProgressFn& progress = {});
inline constexpr int kVisibilityLookSize = 64;
std::array<View, 3> visibilityLooks(const View& view, const Vec3d& lo, const Vec3d& hi);
/// `A`: each look's opacity, row-major, one value per pixel of the look.
void boxFromLooks(const std::array<View, 3>& looks, const std::array<std::vector<float>, 3>& A,
                  Vec3d& lo, Vec3d& hi);

/// Loads desc's data and makes its view: what a single render (and most tests) need.
std::unique_ptr<Scene> buildScene(const SceneDesc& desc);

}  // namespace fieldray
