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
  if (desc.mirrored) right_ = -right_;  // after up: only the image's x turns
  const double aspect = double(width) / height;
  halfHeight_ =
      (orthographic_ ? 0.5 * desc.height : std::tan(0.5 * desc.fovDegrees * M_PI / 180.0)) /
      desc.zoom;
  halfWidth_ = halfHeight_ * aspect;
}

ViewBasis viewBasis(WorldFrame frame) {
  // towardsFront: from the data towards the eye of the front view; right = up × towardsFront.
  switch (frame) {
    case WorldFrame::LPS:  // facing the patient: anterior is −y, superior +z, left +x
      return {Vec3d(0, 0, 1), Vec3d(0, -1, 0), true};
    case WorldFrame::RAS:  // anterior +y, superior +z, left −x
      return {Vec3d(0, 0, 1), Vec3d(0, 1, 0), true};
    case WorldFrame::ZUp:  // Blender's front view: from −y, +x to the right
      return {Vec3d(0, 0, 1), Vec3d(0, -1, 0), true};
    case WorldFrame::DepthDown:  // +z down; from +y, so +x (crosslines) runs to the right
      return {Vec3d(0, 0, -1), Vec3d(0, 1, 0), true};
    case WorldFrame::Unknown:
      break;
  }
  return {Vec3d(0, 1, 0), Vec3d(0, 0, 1), false};
}

CameraDesc framingCamera(const Vec3d& boxMin, const Vec3d& boxMax, const CameraDesc& request,
                         int width, int height, WorldFrame frame) {
  CameraDesc c = request;
  c.given = true;
  c.target = 0.5 * (boxMin + boxMax);
  const Vec3d size = boxMax - boxMin;
  const ViewBasis basis = viewBasis(frame);
  const Vec3d U = basis.up, F = basis.towardsFront, R = U.cross(F);
  CameraView view = request.view;
  const Vec3d givenUp = request.up.unitSafe();
  if (view == CameraView::Auto && isAnatomical(frame)) view = CameraView::Front;
  if (view == CameraView::Auto) {
    // The broadest side faces the camera: look along the shortest axis (the front's axis, then
    // the right's on ties), among the axes across the up that is given or that the data's
    // convention states (a seismic cube's time down: look at its broadest vertical side).
    const Vec3d upAcross = request.upGiven ? givenUp : U;
    const bool constrained = request.upGiven || basis.stated;
    const auto across = [&](int axis) { return !constrained || std::abs(upAcross[axis]) < 0.9; };
    auto axisOf = [](const Vec3d& v) {
      return std::abs(v.x()) > 0.9 ? 0 : std::abs(v.y()) > 0.9 ? 1 : 2;
    };
    const int order[3] = {axisOf(F), axisOf(R), axisOf(U)};
    int best = -1;
    for (int axis : order)
      if (across(axis) && (best < 0 || size[axis] < size[best])) best = axis;
    if (best < 0) best = order[0];
    view = best == order[0]   ? CameraView::Front
           : best == order[1] ? CameraView::Right
                              : CameraView::Top;
  }
  // Anatomical data: left and right are the patient's sides, which face the front view's
  // right and left.
  const double side = isAnatomical(frame) ? -1 : 1;
  Vec3d towardsEye = F, up = U;
  switch (view) {
    case CameraView::Back:
    case CameraView::Posterior:
      towardsEye = -F;
      break;
    case CameraView::Left:
      towardsEye = -side * R;
      break;
    case CameraView::Right:
      towardsEye = side * R;
      break;
    case CameraView::Top:
      towardsEye = U, up = isAnatomical(frame) ? F : -F;
      break;
    case CameraView::Superior:
      towardsEye = U, up = F;  // the nose up, as 3D Slicer shows it
      break;
    case CameraView::Bottom:
    case CameraView::Inferior:
      towardsEye = -U, up = F;
      break;
    case CameraView::Iso:
      towardsEye = (R + U + F) / std::sqrt(3.0);
      break;
    case CameraView::Front:
    case CameraView::Anterior:
    case CameraView::Auto:
      break;
  }
  // A given up wins unless it is (nearly) along the view, where it says nothing.
  if (request.upGiven && givenUp.cross(towardsEye).length() > 1e-3) up = givenUp;
  c.up = up;
  // Camera axes, and the box corners in them: x right, y up, z towards the eye.
  const Vec3d right = up.cross(towardsEye).unitSafe(), trueUp = towardsEye.cross(right);
  const double aspect = double(width) / height, margin = 0.95;
  // The field of view spans the image's longer side: a wide image is framed from as far as a
  // square one, not from close up with a very wide horizontal angle (strong distortion).
  if (aspect > 1)
    c.fovDegrees = 2 * std::atan(std::tan(0.5 * c.fovDegrees * M_PI / 180) / aspect) * 180 / M_PI;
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
