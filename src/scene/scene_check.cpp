#include "fieldray/scene/scene_check.h"

#include <cmath>
#include <string>

#include "fieldray/util/error.h"
#include "fieldray/util/number_text.h"

namespace fieldray {
namespace {

bool finite(const Vec3d& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

}  // namespace

void checkSceneDesc(const SceneDesc& desc) {
  auto fail = [&](const std::string& path, const std::string& why) {
    throw InputError(desc.file, path, why);
  };
  auto within = [&](double v, double lo, double hi, const std::string& path) {
    if (!(v >= lo && v <= hi))
      fail(path,
           "must be in [" + numberText(lo) + ", " + numberText(hi) + "], got " + numberText(v));
  };
  const ImageDesc& im = desc.image;
  within(im.width, 1, 16384, "image.width");
  within(im.height, 1, 16384, "image.height");
  if (double(im.width) * im.height > 64.0 * 1024 * 1024)
    fail("image", "exceeds the limit of 64 Mpixel");

  const CameraDesc& c = desc.camera;
  within(c.fovDegrees, 1e-3, 179, "camera.fov");
  within(c.zoom, 1e-3, 1e3, "camera.zoom");
  if (!(c.height > 0) || !std::isfinite(c.height)) fail("camera.height", "must be > 0");
  if (!finite(c.up) || !(c.up.length() > 0)) fail("camera.up", "must be a nonzero vector");
  if (c.given) {
    if (!finite(c.eye) || !finite(c.target)) fail("camera", "eye and target must be finite");
    const Vec3d forward = c.target - c.eye;
    if (!std::isfinite(forward.length()))
      fail("camera", "eye, target and up must be within ~1e154 of each other");
    if (!(forward.length() > 1e-6 * (1 + c.eye.length())))
      fail("camera", "eye and target (nearly) coincide");
    if (forward.cross(c.up).length() <= 1e-12 * forward.length() * c.up.length())
      fail("camera", "up is parallel to the view direction (or zero)");
  }
  if (c.boxGiven)
    for (int a = 0; a < 3; ++a)
      if (!(c.boxHi[a] >= c.boxLo[a]) || !std::isfinite(c.boxHi[a] - c.boxLo[a]))
        fail("camera.box", "box max must be at least min on every axis, both finite");

  const ModelDesc& m = desc.model;
  if (!(m.tau > 0) || !std::isfinite(m.tau)) fail("model.tau", "must be > 0 and finite");
  within(m.gamma, 1e-3, 1000, "model.gamma");
  within(m.step, 1e-4, 1e4, "model.step");
  within(m.ambient, 0, 1e6, "model.ambient");
  for (std::size_t i = 0; i < desc.lights.size(); ++i) {
    const LightDesc& l = desc.lights[i];
    const std::string path = "lights[" + std::to_string(i) + "]";
    if (!finite(l.direction) || std::abs(l.direction.length() - 1) > 1e-6)
      fail(path + ".direction", "must be a unit vector");
    within(l.weight, 0, 1e6, path + ".weight");
  }
  for (std::size_t i = 0; i < desc.clips.size(); ++i) {
    const ClipDesc& p = desc.clips[i];
    if (!finite(p.point) || !finite(p.normal) || std::abs(p.normal.length() - 1) > 1e-6)
      fail("clip[" + std::to_string(i) + "]", "point finite, normal a unit vector");
  }
  if (!std::isfinite(desc.orbitDegrees)) fail("animation.degrees", "must be finite");
  const ThresholdDesc& t = desc.threshold;
  if (!std::isfinite(t.value) || !std::isfinite(t.lo) || !std::isfinite(t.hi))
    fail("threshold", "values must be finite");
  within(t.ambient, 0, 1, "threshold.ambient");
}

}  // namespace fieldray
