// Pinhole and orthographic cameras of docs/design.md §2, in the fitted world.
// Pixel (x, y), x right and y down, shoots through image-plane point ((x+0.5)/W, (y+0.5)/H).
// Ray parameters t are world distances: from the eye (perspective) or from the plane through
// the eye perpendicular to the view direction (orthographic).
#pragma once

#include "fieldray/math/geometry.h"
#include "fieldray/scene/scene_desc.h"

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

 private:
  Vec3d eye_, forward_, right_, up_;
  double halfWidth_, halfHeight_;
  int width_, height_;
  bool orthographic_;
};

/// A camera that frames a box: perspective, 30° field of view, looking down −z at its centre.
CameraDesc framingCamera(const Vec3d& boxMin, const Vec3d& boxMax);

}  // namespace fieldray
