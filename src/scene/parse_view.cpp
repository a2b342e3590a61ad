// The view keys of a scene (docs/design.md §5): camera, image, model, lights, colour, clip
// planes, the modes' blocks and the animation. Each parser validates its block and names the
// JSON path of a bad value; scene_parse.cpp calls them.
#include <algorithm>
#include <cmath>

#include "fieldray/model/properties.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"
#include "scene_blocks.h"

namespace fieldray::scene_blocks {
namespace {

/// A JSON array of objects, each read by parseOne(reader, item) and checked for unknown keys.
template <class T, class ParseOne>
std::vector<T> listOf(const JsonNode& node, ParseOne&& parseOne) {
  std::vector<T> out;
  for (const JsonNode& item : node.items()) {
    ObjectReader obj(item);
    T value;
    parseOne(obj, value);
    obj.finish();
    out.push_back(value);
  }
  return out;
}

/// M, D, I, C, A, or an attribute's property "name.peak" / "name.mean" (docs/design.md §1b;
/// whether the scene has that attribute is checked where the view meets the data).
void parseProperty(const JsonNode& node, ChannelDesc& ch) {
  const std::string s = node.isString() ? node.string() : "";
  const auto dot = s.rfind('.');
  if (dot != std::string::npos && dot > 0) {
    const std::string which = s.substr(dot + 1);
    if (which != "peak" && which != "mean")
      node.fail("an attribute's properties are name.peak and name.mean, not \"" + s + "\"");
    ch.attribute = s;
    return;
  }
  ch.attribute.clear();
  std::string names;
  for (const PropertyInfo& p : kProperties) {
    if (s == p.name) {
      ch.property = p.property;
      return;
    }
    names += std::string(names.empty() ? "" : ", ") + p.name;
  }
  node.fail("expected one of " + names + " or an attribute's \"name.peak\" or \"name.mean\", got " +
            node.json().dump());
}

void parseChannel(const JsonNode& node, ChannelDesc& ch, bool isHue, bool logScale) {
  ch.logScale = logScale;
  const double maxConstant = isHue ? 360 : 1;
  if (node.isString()) {
    ch.source = ChannelDesc::Source::Property;
    parseProperty(node, ch);
    return;
  }
  if (node.isNumber()) {
    ch.source = ChannelDesc::Source::Constant;
    ch.constant = node.number(0, maxConstant);
    return;
  }
  ObjectReader obj(node);
  if (auto c = obj.get("constant")) {
    ch.source = ChannelDesc::Source::Constant;
    ch.constant = c->number(0, maxConstant);
  } else {
    ch.source = ChannelDesc::Source::Property;
    parseProperty(obj.require("property"), ch);
    auto range = obj.get("range");
    auto pct = obj.get("percentile");
    if (range && pct) pct->fail("give either \"range\" or \"percentile\", not both");
    if (range) {
      const auto v = range->numbers(2);
      if (!(v[1] > v[0])) range->fail("range must be [lo, hi] with hi > lo");
      ch.rangeMode = ChannelDesc::RangeMode::Fixed;
      ch.range = {v[0], v[1]};
    } else if (pct) {
      const auto v = pct->numbers(2);
      if (!(v[0] >= 0 && v[1] <= 100 && v[1] > v[0]))
        pct->fail("percentiles must satisfy 0 <= lo < hi <= 100");
      ch.rangeMode = ChannelDesc::RangeMode::Percentile;
      ch.range = {v[0], v[1]};
    }
    if (auto inv = obj.get("invert")) ch.invert = inv->boolean();
    if (auto scale = obj.get("scale")) ch.logScale = scale->choice({"linear", "log"}) == "log";
    if (ch.logScale && ch.rangeMode == ChannelDesc::RangeMode::Fixed && !(ch.range.lo > 0))
      range->fail("a log scale needs a range with lo > 0");
    if (auto e = obj.get("exponent")) ch.exponent = e->number(0.05, 20);
    if (auto to = obj.get("to")) {
      const auto v = to->numbers(2);
      if (!(v[0] >= 0 && v[1] <= 1 && v[0] <= v[1])) to->fail("to must be [lo, hi] in [0, 1]");
      ch.to = {v[0], v[1]};
    }
  }
  obj.finish();
}

SlicePlane parseSlicePlane(const JsonNode& node) {
  ObjectReader obj(node);
  SlicePlane p;
  p.path = node.path();
  if (auto axis = obj.get("axis")) {
    const std::string a = axis->choice({"x", "y", "z"});
    p.axis = a == "x" ? 0 : a == "y" ? 1 : 2;
    if (auto at = obj.get("at")) p.at = at->number(0, 1);
  } else {
    p.point = obj.require("point").vec3();
    p.normal = obj.require("normal").unitVec3();
  }
  obj.finish();
  return p;
}

}  // namespace

CameraDesc parseCamera(const JsonNode& node) {
  ObjectReader obj(node);
  CameraDesc c;
  if (auto p = obj.get("projection"))
    c.projection = p->choice({"perspective", "orthographic"}) == "perspective"
                       ? Projection::Perspective
                       : Projection::Orthographic;
  const auto v = obj.get("view");
  // A framing camera from a named direction, or from `auto` when a block names neither view
  // nor eye (`--set camera.zoom=2` on a scene without a camera): eye, target and up follow
  // from the extent.
  if (v || (!obj.has("eye") && !obj.has("target"))) {
    if (v) {
      for (const char* key : {"eye", "target"})
        if (obj.has(key)) v->fail(std::string("give either \"view\" or \"") + key + "\", not both");
      const std::string view = v->choice(
          std::vector<std::string>(std::begin(kCameraViewNames), std::end(kCameraViewNames)));
      for (int i = 0; i < kCameraViewCount; ++i)
        if (view == kCameraViewNames[i]) c.view = CameraView(i);
    }
    if (auto f = obj.get("fov")) c.fovDegrees = f->number(1e-3, 179);
    if (auto z = obj.get("zoom")) c.zoom = z->number(1e-3, 1e3);
    if (auto f = obj.get("frame")) c.frameExtent = f->choice({"data", "extent"}) == "extent";
    if (auto b = obj.get("box")) {
      // A box to frame, in the fitted world: an animation holds its framing still with it.
      if (obj.has("frame")) b->fail("give either \"box\" or \"frame\", not both");
      const auto corners = b->items();
      if (corners.size() != 2) b->fail("expected [[xmin, ymin, zmin], [xmax, ymax, zmax]]");
      c.boxLo = corners[0].vec3();
      c.boxHi = corners[1].vec3();
      for (int a = 0; a < 3; ++a)
        if (!(c.boxHi[a] >= c.boxLo[a]) || !std::isfinite(c.boxHi[a] - c.boxLo[a]))
          b->fail("box max must be at least min on every axis, both finite");
      if (!boxHasSize(c.boxLo, c.boxHi))
        b->fail("the box is a point: a framing camera needs some size to frame");
      c.boxGiven = true;
    }
    if (auto u = obj.get("up")) {
      c.up = u->vec3();
      if (!(c.up.length() > 0) || !std::isfinite(c.up.length()))
        u->fail("up must be a nonzero vector");
      c.upGiven = true;
    }
    // An orthographic framing camera fits its height to the box, unless one is given: then
    // that world height, centred where the fit puts the box (it was silently ignored).
    if (auto h = obj.get("height")) c.height = h->positive(), c.heightGiven = true;
    obj.finish();
    return c;
  }
  c.given = true;
  c.eye = obj.require("eye").vec3();
  if (auto t = obj.get("target")) c.target = t->vec3();
  if (auto u = obj.get("up")) c.up = u->vec3();
  // Both are read whatever the projection, so `--set camera.projection=…` switches a scene
  // without editing the other key away; each projection uses its own.
  if (auto f = obj.get("fov")) c.fovDegrees = f->number(1e-3, 179);
  if (auto h = obj.get("height")) c.height = h->positive();
  if (auto z = obj.get("zoom")) c.zoom = z->number(1e-3, 1e3);
  const Vec3d forward = c.target - c.eye;
  if (!std::isfinite(forward.length()) || !std::isfinite(c.up.length()))
    node.fail("eye, target and up must be within ~1e154 of each other (their lengths overflow)");
  // OpenVDB's normalize() leaves vectors shorter than 1e-7 as they are: refuse well above that.
  if (!(forward.length() > 1e-6 * (1 + c.eye.length())))
    node.fail("eye and target (nearly) coincide");
  if (forward.cross(c.up).length() <= 1e-12 * forward.length() * c.up.length())
    node.fail("up is parallel to the view direction (or zero)");
  obj.finish();
  return c;
}

ImageDesc parseImage(const JsonNode& node) {
  ObjectReader obj(node);
  ImageDesc im;
  if (auto w = obj.get("width")) im.width = int(w->integer(1, 16384));
  if (auto h = obj.get("height")) im.height = int(h->integer(1, 16384));
  if (auto a = obj.get("aspect")) im.aspectFromData = a->choice({"fixed", "data"}) == "data";
  if (double(im.width) * im.height > 64.0 * 1024 * 1024)
    node.fail("image of " + std::to_string(im.width) + "x" + std::to_string(im.height) +
              " exceeds the limit of 64 Mpixel");
  obj.finish();
  return im;
}

ModelDesc parseModel(const JsonNode& node, bool haveLights) {
  ObjectReader obj(node);
  ModelDesc m;
  m.phase = haveLights ? PhaseMode::Shaded : PhaseMode::None;
  if (auto t = obj.get("tau")) m.tau = t->positive();
  if (auto g = obj.get("gamma")) m.gamma = g->number(1e-3, 1000);
  if (auto s = obj.get("step")) m.step = s->number(1e-4, 1e4);
  if (auto p = obj.get("phase")) {
    const std::string s = p->choice({"none", "paper", "shaded"});
    m.phase = s == "none" ? PhaseMode::None : s == "paper" ? PhaseMode::Paper : PhaseMode::Shaded;
    if (m.phase != PhaseMode::None && !haveLights) p->fail("a phase function needs \"lights\"");
  }
  if (auto a = obj.get("ambient")) m.ambient = a->number(0, 1e6);
  obj.finish();
  return m;
}

std::vector<LightDesc> parseLights(const JsonNode& node) {
  return listOf<LightDesc>(node, [](ObjectReader& obj, LightDesc& l) {
    l.direction = obj.require("direction").unitVec3();
    if (auto w = obj.get("weight")) l.weight = w->number(0, 1e6);
  });
}

/// `transform`: {"scale": s | [sx, sy, sz], "rotate": [rx, ry, rz] (degrees, about x then y
/// then z), "translate": [x, y, z]} applied in that order, or {"matrix": 4×4 rows}.
std::vector<ClipDesc> parseClips(const JsonNode& node) {
  return listOf<ClipDesc>(node, [](ObjectReader& obj, ClipDesc& c) {
    c.point = obj.require("point").vec3();
    c.normal = obj.require("normal").unitVec3();
    if (auto space = obj.get("space"))
      c.space = space->choice({"data", "fitted"}) == "data" ? Space::Data : Space::Fitted;
  });
}

ThresholdDesc parseThreshold(const JsonNode& node) {
  ObjectReader obj(node);
  ThresholdDesc t;
  auto value = obj.get("value");
  auto window = obj.get("window");
  if (value && window) window->fail("give either \"value\" or \"window\", not both");
  if (!value && !window) node.fail("needs \"value\" or \"window\"");
  if (value) t.value = value->number();
  if (window) {
    const auto w = window->numbers(2);
    if (!(w[1] > w[0])) window->fail("window must be [lo, hi] with hi > lo");
    t.window = true;
    t.lo = w[0];
    t.hi = w[1];
  }
  if (auto c = obj.get("color")) {
    if (c->isString()) {
      if (c->choice({"value"}) == "value") t.colorByValue = true;
    } else {
      t.color = c->vec3();
      for (int i = 0; i < 3; ++i)
        if (t.color[i] < 0 || t.color[i] > 1) c->fail("colour components must lie in [0, 1]");
    }
  }
  if (auto a = obj.get("ambient")) t.ambient = a->number(0, 1);
  obj.finish();
  return t;
}

SliceDesc parseSlices(const JsonNode& node) {
  SliceDesc s;
  if (node.isArray()) {
    for (const JsonNode& item : node.items()) s.planes.push_back(parseSlicePlane(item));
  } else {
    ObjectReader obj(node);
    for (const JsonNode& item : obj.require("planes").items())
      s.planes.push_back(parseSlicePlane(item));
    if (auto c = obj.get("color")) s.hue = c->choice({"grey", "hue"}) == "hue";
    if (auto r = obj.get("range")) {
      const auto v = r->numbers(2);
      if (!(v[1] > v[0])) r->fail("range must be [lo, hi] with hi > lo");
      s.range = ValueRange{v[0], v[1]};
    }
    if (auto e = obj.get("emitter")) s.emitter = e->boolean();
    if (auto o = obj.get("opacity")) s.opacity = o->number(0, 1);
    obj.finish();
  }
  if (s.planes.empty()) node.fail("needs at least one plane");
  return s;
}

XrayDesc parseXray(const JsonNode& node) {
  ObjectReader obj(node);
  XrayDesc x;
  if (auto i = obj.get("invert")) x.invert = i->boolean();
  obj.finish();
  return x;
}

AnimationDesc parseAnimation(const JsonNode& node) {
  ObjectReader obj(node);
  AnimationDesc a;
  a.frames = int(obj.require("frames").integer(1, 1000000));
  if (auto orbit = obj.get("orbit")) {
    ObjectReader o(*orbit);
    if (auto axis = o.get("axis")) a.axis = axis->unitVec3();
    a.degrees = o.require("degrees").number(-1e6, 1e6);
    o.finish();
  }
  if (auto r = obj.get("ranges")) a.fixedRanges = r->choice({"animation", "frame"}) == "animation";
  if (auto keys = obj.get("keys")) {
    ObjectReader k(*keys);
    for (auto it = keys->json().begin(); it != keys->json().end(); ++it) {
      const auto listNode = k.get(it.key());
      if (!listNode)
        throw InputError(keys->file(), keys->path() + "." + it.key(),
                         "expected a list of [frame, value], got null");
      const JsonNode list = *listNode;
      AnimationDesc::Key key;
      key.path = it.key();
      double last = -1e300;
      for (const JsonNode& point : list.items()) {
        const auto pair = point.items();
        if (pair.size() != 2) point.fail("expected [frame, value]");
        const double frame = pair[0].number();
        if (!(frame > last)) pair[0].fail("key frames must increase");
        last = frame;
        const bool numeric = pair[1].isNumber() ||
                             (pair[1].isArray() && !pair[1].json().empty() &&
                              std::all_of(pair[1].json().begin(), pair[1].json().end(),
                                          [](const nlohmann::json& v) { return v.is_number(); }));
        if (!numeric) pair[1].fail("key values must be numbers or arrays of numbers");
        if (!key.points.empty() &&
            pair[1].json().is_array() != key.points.front().second.is_array())
          pair[1].fail("all values of a key must have the same shape");
        key.points.emplace_back(frame, pair[1].json());
      }
      if (key.points.empty()) list.fail("needs at least one [frame, value]");
      a.keys.push_back(std::move(key));
    }
  }
  obj.finish();
  return a;
}

}  // namespace fieldray::scene_blocks

namespace fieldray {

ColorDesc parseColor(const JsonNode& node) {
  ColorDesc c;
  if (node.isString()) {  // a look by name: every key at its default
    c.look =
        node.choice({"auto", "paper"}) == "auto" ? ColorDesc::Look::Auto : ColorDesc::Look::Paper;
    return c;
  }
  ObjectReader obj(node);
  if (auto look = obj.get("look"))
    c.look =
        look->choice({"auto", "paper"}) == "auto" ? ColorDesc::Look::Auto : ColorDesc::Look::Paper;
  using scene_blocks::parseChannel;
  bool logScale = false;  // the default of every channel; a channel's own "scale" wins
  if (auto scale = obj.get("scale")) logScale = scale->choice({"linear", "log"}) == "log";
  c.hue.logScale = c.saturation.logScale = c.value.logScale = logScale;
  if (auto h = obj.get("hue")) parseChannel(*h, c.hue, true, logScale), c.given.hue = true;
  if (auto s = obj.get("saturation"))
    parseChannel(*s, c.saturation, false, logScale), c.given.saturation = true;
  if (auto v = obj.get("value")) parseChannel(*v, c.value, false, logScale), c.given.value = true;
  if (auto m = obj.get("map")) {
    c.given.map = true;
    const auto map = namedMapFromName(m->string());
    if (!map) m->fail("unknown colour map \"" + m->string() + "\" (" + namedMapList() + ")");
    c.map = *map;
  }
  if (auto hd = obj.get("hue_degrees")) {
    const auto v = hd->numbers(2);
    for (int i = 0; i < 2; ++i)
      if (v[i] < 0 || v[i] > 360) hd->fail("hue angles must lie in [0, 360]");
    c.hueLow = v[0];
    c.hueHigh = v[1];
  }
  if (auto l = obj.get("legend")) c.legend = l->boolean();
  if (auto b = obj.get("background")) {
    c.background = b->vec3();
    for (int i = 0; i < 3; ++i)
      if (c.background[i] < 0 || c.background[i] > 1)
        b->fail("colour components must lie in [0, 1]");
  }
  obj.finish();
  return c;
}

nlohmann::json vec3Json(const Vec3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json placedCameraJson(const CameraDesc& c) {
  const auto& vec = vec3Json;
  return {{"projection", c.projection == Projection::Orthographic ? "orthographic" : "perspective"},
          {"eye", vec(c.eye)},
          {"target", vec(c.target)},
          {"up", vec(c.up)},
          {"fov", c.fovDegrees},
          {"height", c.height},
          {"zoom", c.zoom}};
}

}  // namespace fieldray
