// The camera and image size as a scene gives them (docs/design.md §2): plain data, resolved
// against the loaded extent by scene/view (a framing camera when none is placed).
#pragma once

#include "fieldray/math/geometry.h"

namespace fieldray {

enum class Projection { Perspective, Orthographic };

/// Where a framing camera looks from, in the data's convention (trace/camera.h): `auto` faces
/// the extent's broadest side (anatomical data: the front). The anatomical names are the
/// patient's sides; `front`, `back`, `top` and `bottom` are anterior, posterior, superior and
/// inferior there, and `left` and `right` the patient's.
enum class CameraView {
  Auto,
  Front,
  Back,
  Left,
  Right,
  Top,
  Bottom,
  Iso,
  Anterior,
  Posterior,
  Superior,
  Inferior
};
/// The names of CameraView, in its order (the scene's `camera.view`, `--view`).
inline constexpr const char* kCameraViewNames[] = {"auto",     "front",     "back",     "left",
                                                   "right",    "top",       "bottom",   "iso",
                                                   "anterior", "posterior", "superior", "inferior"};
inline constexpr int kCameraViewCount = int(sizeof kCameraViewNames / sizeof *kCameraViewNames);
/// The views that only anatomical data has.
inline bool isAnatomicalView(CameraView v) { return v >= CameraView::Anterior; }

struct CameraDesc {
  bool given = false;                  ///< false: frame the extent (build chooses eye and target)
  CameraView view = CameraView::Auto;  ///< the framing camera's direction (when not given)
  Projection projection = Projection::Perspective;
  Vec3d eye{0, 0, 2}, target{0, 0, 0}, up{0, 1, 0};
  double fovDegrees = 40;  ///< perspective: vertical field of view
  double height = 1;       ///< orthographic: world height of the view
  /// Magnification about the target: the field of view's tangent (perspective) or the height
  /// (orthographic) divided by it, the eye kept.
  double zoom = 1;
  bool upGiven = false;      ///< a framing camera keeps this up (e.g. [0, 0, -1]: time down)
  bool heightGiven = false;  ///< an orthographic framing camera keeps this height
  /// A framing camera frames where the emitter is visible (scene/view.cpp), or the extent.
  bool frameExtent = false;
  /// A framing camera frames this box of the fitted world instead of finding one: an
  /// animation's, found once over its frames (session/animation_look.h), so it holds still.
  bool boxGiven = false;
  Vec3d boxLo{0, 0, 0}, boxHi{0, 0, 0};
  /// The world is left-handed (FieldInfo::leftHanded): the image's x runs along up × forward,
  /// not forward × up, so the picture is not the mirror image. Set by makeView from the data;
  /// never parsed or written.
  bool mirrored = false;
};

/// Whether a framing box has a size a camera can stand back from: its diagonal beyond float
/// rounding of its position (a point box put the eye on the target).
inline bool boxHasSize(const Vec3d& lo, const Vec3d& hi) {
  return (hi - lo).length() > 1e-9 * (1 + 0.5 * (lo + hi).length());
}

struct ImageDesc {
  int width = 512, height = 512;
  /// `"aspect": "data"` (a quick look's): a framing camera shapes the image to what it frames,
  /// about width × height pixels, up to 3:1 either way (a 10:1 pipe gets a wide image).
  bool aspectFromData = false;
};

}  // namespace fieldray
