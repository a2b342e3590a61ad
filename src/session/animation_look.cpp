#include "fieldray/session/animation_look.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fieldray/color/auto_look.h"
#include "fieldray/color/color_map.h"
#include "fieldray/scene/animation.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/session/session.h"
#include "fieldray/trace/render.h"

namespace fieldray {
namespace {

/// Appends b's pixels below a's (the same width): the pooled image a colour mapping resolves
/// its percentiles over.
void appendRows(PropertyImage& pool, const PropertyImage& b) {
  if (pool.width == 0) {
    pool = b;
    return;
  }
  const auto from = b.properties();
  const auto to = pool.properties();
  for (std::size_t c = 0; c < from.size(); ++c)
    to[c]->insert(to[c]->end(), from[c]->begin(), from[c]->end());
  for (std::size_t k = 0; k < pool.attributes.size() && k < b.attributes.size(); ++k) {
    auto& a = pool.attributes[k];
    a.peak.insert(a.peak.end(), b.attributes[k].peak.begin(), b.attributes[k].peak.end());
    a.mean.insert(a.mean.end(), b.attributes[k].mean.begin(), b.attributes[k].mean.end());
  }
  pool.height += b.height;
}

bool keysDriveTheColour(const AnimationDesc& animation) {
  return std::any_of(animation.keys.begin(), animation.keys.end(), [](const auto& key) {
    return key.path == "color" || key.path.rfind("color.", 0) == 0;
  });
}

/// `color` with each property channel's range fixed at the one it resolves to over `pool`.
ColorDesc fixedOver(const ColorDesc& given, const PropertyImage& pool, const LegendUnits& units) {
  ColorDesc color = resolveLook(given, pool, units);
  const ColorRanges ranges = resolveColorRanges(color, pool);
  const std::pair<ChannelDesc*, const ValueRange*> channels[] = {
      {&color.hue, &ranges.hue},
      {&color.saturation, &ranges.saturation},
      {&color.value, &ranges.value}};
  for (const auto& [ch, range] : channels)
    if (ch->source == ChannelDesc::Source::Property) {
      ch->rangeMode = ChannelDesc::RangeMode::Fixed;
      ch->range = *range;
    }
  color.look = ColorDesc::Look::Paper;  // every channel spelled out
  color.given = {true, true, true, true};
  return color;
}

}  // namespace

std::vector<int> lookSampleFrames(int frames) {
  const int n = std::min(frames, 32);
  std::vector<int> sample;
  for (int i = 0; i < n; ++i)
    sample.push_back(n == 1 ? 0 : int(std::lround(double(i) * (frames - 1) / (n - 1))));
  return sample;
}

AnimationLook resolveAnimationLook(Session& session, const nlohmann::json& json,
                                   const SceneDesc& desc) {
  return resolveAnimationLook([&](const SceneDesc& frame) { return session.render(frame); }, json,
                              desc);
}

AnimationLook resolveAnimationLook(const LookRenderFn& render, const nlohmann::json& json,
                                   const SceneDesc& desc) {
  AnimationLook look;
  const bool emitter = desc.mode == Mode::Emitter || desc.mode == Mode::Xray;
  const bool fixColour =
      emitter && desc.animation.fixedRanges && !keysDriveTheColour(desc.animation);
  if (desc.camera.given && !fixColour) return look;
  const auto t0 = std::chrono::steady_clock::now();
  PropertyImage pool;
  LegendUnits units;  // the last frame sampled: the first
  std::vector<int> frames = lookSampleFrames(desc.animation.frames);
  std::reverse(frames.begin(), frames.end());
  for (int k : frames) {
    SceneDesc frame = frameScene(json, desc, k);
    const int w = std::min(frame.image.width, 128);
    frame.image.height =
        std::max(1, int(std::lround(double(frame.image.height) * w / frame.image.width)));
    frame.image.width = w;
    frame.color.legend = false;
    const Rendering r = render(frame);
    ++look.sampledFrames;
    look.loads += r.loaded;
    if (!desc.camera.given) {
      if (!look.box) look.box = {r.view.framedLo, r.view.framedHi};
      for (int a = 0; a < 3; ++a) {
        look.box->first[a] = std::min(look.box->first[a], r.view.framedLo[a]);
        look.box->second[a] = std::max(look.box->second[a], r.view.framedHi[a]);
      }
    }
    if (fixColour && !r.image.channels.empty()) {
      appendRows(pool, propertiesOfImage(r.image, desc.file));
      units = legendUnitsOf(r.view);
    }
  }
  if (fixColour) look.color = fixedOver(desc.color, pool, units);
  look.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return look;
}

SceneDesc applyAnimationLook(const AnimationLook& look, SceneDesc frame) {
  if (look.box && !frame.camera.given) {
    frame.camera.boxGiven = true;
    frame.camera.boxLo = look.box->first;
    frame.camera.boxHi = look.box->second;
    // And in the frame's scene (its metadata, --save-scene), so that the frame renders alone
    // as it does in the animation.
    nlohmann::json& camera = frame.source["camera"];
    if (!camera.is_object()) camera = nlohmann::json::object();
    if (!camera.contains("view")) camera["view"] = "auto";
    camera.erase("frame");
    camera["box"] = {vec3Json(look.box->first), vec3Json(look.box->second)};
  }
  if (look.color) {
    const bool legend = frame.color.legend;
    const Vec3d background = frame.color.background;
    frame.color = *look.color;
    frame.color.legend = legend;
    frame.color.background = background;
    frame.source["color"] = colorToJson(frame.color);
  }
  return frame;
}

}  // namespace fieldray
