// Making a view of loaded data (docs/design.md §5): the View (trace/render_inputs.h) of a
// scene's view keys — camera, image size, model, mode, lights, clip planes, colour,
// threshold, slices — resolved against the loaded data's fitted world. Cheap; one per image.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "fieldray/color/color_map.h"
#include "fieldray/scene/scene_data.h"
#include "fieldray/trace/render_inputs.h"

namespace fieldray {

/// The opacity A of every pixel of a look at the data (row-major), as the caller renders it:
/// renderOpacity for a caller that holds all the data, a composite of its ranks' parts for
/// fieldray-mpi (every rank gets the same values, so every rank frames alike). A look in
/// threshold mode sees the surface: A is 1 where a ray hits it, else 0.
using OpacityFn = std::function<std::vector<float>(const View& look)>;

/// The opacity of `look` traced over `data`; `progress` is called with 0 per tile (so an
/// interrupt stops the framing looks too).
std::vector<float> renderOpacity(const SceneData& data, const View& look,
                                 const ProgressFn& progress = {});

/// The view keys of desc resolved against data (which must be loaded from desc's data keys).
/// A framing camera of the emitter's modes and of threshold mode frames what is visible, the
/// emitter or the surface (visibleBox), then fits its silhouette (fitSilhouette), unless `camera.frame` is "extent" or a
/// `camera.box` is given. `opacity` renders the looks both take (renderOpacity by default).
View makeView(const SceneData& data, const SceneDesc& desc, const OpacityFn& opacity = {});

/// Where the view's emitter is visible: three orthographic looks along the axes of n² pixels,
/// n = √(width · height / 3) within [4, kVisibilityLookSize] (visibilityLooks: the looks cost
/// about one render of the image at most), each bounding the two axes across it where a
/// pixel's A reaches 5 % of the look's largest A; each axis keeps the tighter of its two
/// bounds, grown by a pixel (boxFromLooks). The looks use the view's model, range, transfer
/// and clips, so what is framed is what the picture shows: a Gaussian's tails and a scan's
/// faint floor are not. [lo, hi] is unchanged when nothing is visible.
void visibleBox(const View& view, Vec3d& lo, Vec3d& hi, const OpacityFn& opacity);
inline constexpr int kVisibilityLookSize = 64;
/// The most samples a ray across the extent's diagonal may take (makeView refuses more): a
/// 2048³ grid at step 0.001 takes 3.5 million.
inline constexpr double kMaxSamplesPerRay = 1 << 23;
/// Where empty space is skipped (a VDB's active spans), the most samples inside one voxel
/// instead: step 0.5 in a voxel 32768 times as long as it is thin.
inline constexpr double kMaxSamplesPerVoxel = 1 << 16;
/// What framing counts as visible: a pixel whose A reaches this share of the look's largest A
/// (the visibility looks and the silhouette previews alike).
inline constexpr double kVisibleShare = kShownShare;  // color/color_map.h: one share
std::array<View, 3> visibilityLooks(const View& view, const Vec3d& lo, const Vec3d& hi);
/// `A`: each look's opacity, row-major, one value per pixel of the look.
void boxFromLooks(const std::array<View, 3>& looks, const std::array<std::vector<float>, 3>& A,
                  Vec3d& lo, Vec3d& hi);

/// `framed` (a camera that frames a box, zoom 1) moved so that what it sees of the emitter
/// fills the frame: a box's corners frame a diagonal plume with room to spare. Up to three
/// small previews (kSilhouettePreviewSize on the long side) each re-centre the silhouette (the
/// pixels where A reaches 5 % of the largest) and move the eye along the view, or scale an
/// orthographic height, until its larger side fills kSilhouetteFill of the frame; the last
/// camera whose preview leaves the silhouette inside the frame is kept.
CameraDesc fitSilhouette(const View& view, const CameraDesc& framed, const OpacityFn& opacity);
inline constexpr int kSilhouettePreviewSize = 96;
inline constexpr double kSilhouetteFill = 0.95;

/// Loads desc's data and makes its view: what a single render (and most tests) need.
std::unique_ptr<Scene> buildScene(const SceneDesc& desc);

}  // namespace fieldray
