#include "fieldray/trace/camera.h"

#include <algorithm>
#include <cmath>

namespace fieldray {

Camera::Camera(const CameraDesc& desc, int width, int height)
    : width_(width), height_(height), orthographic_(desc.projection == Projection::Orthographic) {
  eye_ = desc.eye;
  // Divided, not Vec3d::normalize(), which silently keeps vectors shorter than 1e-7 (the scene
  // parser refuses cameras that degenerate).
  forward_ = desc.target - desc.eye;
  forward_ /= forward_.length();
  right_ = forward_.cross(desc.up);
  right_ /= right_.length();
  up_ = right_.cross(forward_);
  const double aspect = double(width) / height;
  halfHeight_ = orthographic_ ? 0.5 * desc.height : std::tan(0.5 * desc.fovDegrees * M_PI / 180.0);
  halfWidth_ = halfHeight_ * aspect;
}

CameraDesc framingCamera(const Vec3d& boxMin, const Vec3d& boxMax, const CameraDesc& request,
                         int width, int height) {
  CameraDesc c = request;
  c.given = true;
  c.target = 0.5 * (boxMin + boxMax);
  const Vec3d size = boxMax - boxMin;
  CameraView view = request.view;
  if (view == CameraView::Auto) {
    // The broadest side faces the camera: look along the shortest axis (z on ties).
    view = size.z() <= size.x() && size.z() <= size.y() ? CameraView::Front
           : size.x() <= size.y()                       ? CameraView::Right
                                                        : CameraView::Top;
  }
  Vec3d towardsEye(0, 0, 1), up(0, 1, 0);
  switch (view) {
    case CameraView::Back:
      towardsEye = Vec3d(0, 0, -1);
      break;
    case CameraView::Left:
      towardsEye = Vec3d(-1, 0, 0);
      break;
    case CameraView::Right:
      towardsEye = Vec3d(1, 0, 0);
      break;
    case CameraView::Top:
      towardsEye = Vec3d(0, 1, 0), up = Vec3d(0, 0, -1);
      break;
    case CameraView::Bottom:
      towardsEye = Vec3d(0, -1, 0), up = Vec3d(0, 0, 1);
      break;
    case CameraView::Iso:
      towardsEye = Vec3d(1, 1, 1) / std::sqrt(3.0);
      break;
    case CameraView::Front:
    case CameraView::Auto:
      break;
  }
  c.up = up;
  // Camera axes, and the box corners in them: x right, y up, z towards the eye.
  const Vec3d right = up.cross(towardsEye).unitSafe(), trueUp = towardsEye.cross(right);
  const double aspect = double(width) / height, margin = 0.95;
  double distance = 0, halfHeight = 0;
  const double tanV = std::tan(0.5 * c.fovDegrees * M_PI / 180) * margin, tanH = tanV * aspect;
  for (int k = 0; k < 8; ++k) {
    const Vec3d corner(k & 1 ? boxMax.x() : boxMin.x(), k & 2 ? boxMax.y() : boxMin.y(),
                       k & 4 ? boxMax.z() : boxMin.z());
    const Vec3d q = corner - c.target;
    const double x = std::abs(q.dot(right)), y = std::abs(q.dot(trueUp)), z = q.dot(towardsEye);
    distance = std::max({distance, z + x / tanH, z + y / tanV});
    halfHeight = std::max({halfHeight, y / margin, x / (aspect * margin)});
  }
  if (c.projection == Projection::Orthographic) {
    c.height = 2 * halfHeight;
    distance = std::max(distance, 2 * size.length());  // anywhere outside the box
  }
  c.eye = c.target + towardsEye * distance;
  return c;
}

}  // namespace fieldray
