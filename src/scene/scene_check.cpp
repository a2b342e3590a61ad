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
  if (c.boxGiven) {
    for (int a = 0; a < 3; ++a)
      if (!(c.boxHi[a] >= c.boxLo[a]) || !std::isfinite(c.boxHi[a] - c.boxLo[a]))
        fail("camera.box", "box max must be at least min on every axis, both finite");
    if (!boxHasSize(c.boxLo, c.boxHi))
      fail("camera.box", "the box is a point: a framing camera needs some size to frame");
  }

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

  auto checkRange = [&](const ValueRange& r, const std::string& path) {
    if (!(r.hi > r.lo) || !std::isfinite(r.hi - r.lo) || !std::isfinite(1 / (r.hi - r.lo)))
      fail(path, "must be [lo, hi] with hi > lo, hi − lo and its inverse finite");
  };
  if (desc.field.range) checkRange(*desc.field.range, "field.range");
  const auto& knots = desc.field.transfer;
  if (knots.size() == 1) fail("field.transfer", "a transfer function needs at least two knots");
  for (std::size_t k = 0; k < knots.size(); ++k) {
    if (!std::isfinite(knots[k].first) || !(knots[k].second >= 0 && knots[k].second <= 1))
      fail("field.transfer", "knots are [finite value, density in [0, 1]]");
    if (k && !(knots[k].first > knots[k - 1].first))
      fail("field.transfer", "knot values must increase strictly");
  }

  const std::pair<const ChannelDesc*, const char*> channels[] = {
      {&desc.color.hue, "color.hue"},
      {&desc.color.saturation, "color.saturation"},
      {&desc.color.value, "color.value"}};
  for (const auto& [ch, path] : channels) {
    const std::string at = path;
    within(ch->constant, 0, at == "color.hue" ? 360 : 1, at);
    // A resolved range may be flat (an animation's look over frames of one value): the colour
    // phase puts every pixel at the top then; the parser asks hi > lo of what a user writes.
    if (ch->rangeMode == ChannelDesc::RangeMode::Fixed &&
        !(std::isfinite(ch->range.lo) && std::isfinite(ch->range.hi) &&
          ch->range.hi >= ch->range.lo && std::isfinite(ch->range.hi - ch->range.lo)))
      fail(at + ".range", "must be [lo, hi], finite, with hi >= lo");
    if (ch->rangeMode == ChannelDesc::RangeMode::Percentile &&
        !(ch->range.lo >= 0 && ch->range.hi <= 100 && ch->range.hi > ch->range.lo))
      fail(at + ".percentile", "percentiles must satisfy 0 <= lo < hi <= 100");
    if (ch->logScale && ch->rangeMode == ChannelDesc::RangeMode::Fixed && !(ch->range.lo > 0))
      fail(at + ".range", "a log scale needs a range with lo > 0");
    within(ch->exponent, 0.05, 20, at + ".exponent");
    if (!(ch->to.lo >= 0 && ch->to.hi <= 1 && ch->to.lo <= ch->to.hi))
      fail(at + ".to", "to must be [lo, hi] in [0, 1]");
  }

  const SliceDesc& sl = desc.slices;
  for (std::size_t i = 0; i < sl.planes.size(); ++i) {
    const SlicePlane& p = sl.planes[i];
    const std::string path = "slices.planes[" + std::to_string(i) + "]";
    if (p.axis < -1 || p.axis > 2) fail(path + ".axis", "must be x, y or z");
    if (p.axis >= 0) within(p.at, 0, 1, path + ".at");
    if (p.axis < 0 &&
        (!finite(p.point) || !finite(p.normal) || std::abs(p.normal.length() - 1) > 1e-6))
      fail(path, "point finite, normal a unit vector");
  }
  if (desc.mode == Mode::Slice && sl.planes.empty())
    fail("slices", "mode \"slice\" needs at least one plane");
  within(sl.opacity, 0, 1, "slices.opacity");
  if (sl.range) checkRange(*sl.range, "slices.range");
  const ThresholdDesc& t = desc.threshold;
  if (!std::isfinite(t.value) || !std::isfinite(t.lo) || !std::isfinite(t.hi))
    fail("threshold", "values must be finite");
  within(t.ambient, 0, 1, "threshold.ambient");
}

}  // namespace fieldray
