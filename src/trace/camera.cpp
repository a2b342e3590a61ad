#include "fieldray/trace/camera.h"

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

CameraDesc framingCamera(const Vec3d& boxMin, const Vec3d& boxMax) {
  CameraDesc c;
  c.projection = Projection::Perspective;
  c.fovDegrees = 30;
  c.target = 0.5 * (boxMin + boxMax);
  const double radius = 0.5 * (boxMax - boxMin).length();
  const double distance = 1.05 * radius / std::sin(0.5 * c.fovDegrees * M_PI / 180.0);
  c.eye = c.target + Vec3d(0, 0, distance);
  c.up = Vec3d(0, 1, 0);
  return c;
}

}  // namespace fieldray
