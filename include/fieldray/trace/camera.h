// Pinhole and orthographic cameras of docs/design.md §2, in the fitted world.
// Pixel (x, y), x right and y down, shoots through image-plane point ((x+0.5)/W, (y+0.5)/H).
// Ray parameters t are world distances: from the eye (perspective) or from the plane through
// the eye perpendicular to the view direction (orthographic).
#pragma once

#include "fieldray/field/field_info.h"
#include "fieldray/math/geometry.h"
#include "fieldray/trace/camera_desc.h"

namespace fieldray {

class Camera {
 public:
  Camera(const CameraDesc& desc, int width, int height);

  /// The unit-direction ray of pixel (x, y), starting at t = 0.
  WorldRay pixelRay(int x, int y) const {
    const double sx = (2.0 * (x + 0.5) / width_ - 1.0) * halfWidth_;
    const double sy = (1.0 - 2.0 * (y + 0.5) / height_) * halfHeight_;
    if (orthographic_) return WorldRay(eye_ + right_ * sx + up_ * sy, forward_);
    Vec3d dir = forward_ + right_ * sx + up_ * sy;
    dir.normalize();
    return WorldRay(eye_, dir);
  }

  const Vec3d& eye() const { return eye_; }
  const Vec3d& forward() const { return forward_; }
  const Vec3d& right() const { return right_; }
  const Vec3d& up() const { return up_; }
  /// Half the image's width and height: on the plane one unit ahead of the eye (perspective),
  /// or in world units (orthographic).
  double halfWidth() const { return halfWidth_; }
  double halfHeight() const { return halfHeight_; }

 private:
  Vec3d eye_, forward_, right_, up_;
  double halfWidth_, halfHeight_;
  int width_, height_;
  bool orthographic_;
};

/// The directions a data convention shows (docs/design.md §2 "Default views"), in the data's
/// world (the fit is a uniform scale and shift, so also in the fitted world): `up` is drawn up,
/// and the front view's eye lies along `towardsFront`; right = up × towardsFront.
struct ViewBasis {
  Vec3d up, towardsFront;
  bool stated = false;  ///< the file states its frame (else +y up by default)
};
ViewBasis viewBasis(WorldFrame frame);

/// A camera that looks at the box [boxMin, boxMax] from `request.view` in the basis of
/// `frame` (auto: along the box's shortest axis across the up, i.e. at its broadest side;
/// anatomical data: from the front), with request's projection and fov, and fits the box's
/// projected corners into a width × height image with a 5% margin. A given `request.up` wins.
CameraDesc framingCamera(const Vec3d& boxMin, const Vec3d& boxMax, const CameraDesc& request,
                         int width, int height, WorldFrame frame = WorldFrame::Unknown);

}  // namespace fieldray
