#include "fieldray/scene/scene_parse.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fieldray/io/formats.h"
#include "fieldray/util/error.h"

namespace fieldray {
namespace fs = std::filesystem;

const char* propertyName(Property p) {
  switch (p) {
    case Property::M:
      return "M";
    case Property::D:
      return "D";
    case Property::I:
      return "I";
    case Property::C:
      return "C";
    case Property::A:
      return "A";
  }
  return "?";
}

ColorDesc::ColorDesc() {
  hue.property = Property::M;
  saturation.property = Property::D;
  value.property = Property::I;
}

nlohmann::json readJsonFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message starts with "[json.exception.parse_error.101] parse error at ..."
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw InputError(file, "",
                     "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
}

void applyOverride(nlohmann::json& scene, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("", "", "--set expects KEY=VALUE, got \"" + assignment + "\"");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    value = text;  // `--set output=out.png` reads as a string
  }
  nlohmann::json* node = &scene;
  std::size_t pos = 0;
  while (pos < key.size()) {
    std::size_t end = key.find_first_of(".[", pos);
    std::string part = key.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (!part.empty()) {
      if (!node->is_object() && !node->is_null())
        throw InputError("", key,
                         "--set: \"" + part + "\" is inside a value that is not an object");
      node = &(*node)[part];
    }
    if (end == std::string::npos) break;
    if (key[end] == '[') {
      const auto close = key.find(']', end);
      if (close == std::string::npos) throw InputError("", key, "--set: unclosed '['");
      std::size_t index = 0;
      try {
        index = std::stoul(key.substr(end + 1, close - end - 1));
      } catch (const std::exception&) {
        throw InputError("", key, "--set: array index is not a number");
      }
      if (!node->is_array() || index >= node->size())
        throw InputError("", key, "--set: no array element " + std::to_string(index));
      node = &(*node)[index];
      pos = close + 1;
      if (pos < key.size() && key[pos] == '.') ++pos;
    } else {
      pos = end + 1;
    }
  }
  *node = value;
}

namespace {

std::string resolvePath(const std::string& folder, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(folder) / path).lexically_normal().string();
}

std::optional<ValueRange> parseRange(ObjectReader& obj) {
  auto node = obj.get("range");
  if (!node) return std::nullopt;
  const auto v = node->numbers(2);
  if (!(v[1] > v[0])) node->fail("range must be [lo, hi] with hi > lo");
  return ValueRange{v[0], v[1]};
}

SampleType parseSampleType(const JsonNode& node) {
  const std::string s = node.choice({"uint8", "int16", "uint16", "int32", "float32", "float64"});
  if (s == "uint8") return SampleType::UInt8;
  if (s == "int16") return SampleType::Int16;
  if (s == "uint16") return SampleType::UInt16;
  if (s == "int32") return SampleType::Int32;
  if (s == "float32") return SampleType::Float32;
  return SampleType::Float64;
}

FieldDesc parseField(const JsonNode& node, const std::string& folder) {
  ObjectReader obj(node);
  FieldDesc f;
  f.path = node.path();
  std::string type = obj.require("type").choice(
      {"vdb", "raw", "charges", "nrrd", "vtk", "vti", "segy", "mhd", "mesh", "auto"});
  if (type == "auto") {
    // By the file's extension.
    const JsonNode file = obj.require("file");
    const auto format = formatOfFile(file.string());
    if (!format)
      file.fail("cannot tell the format of \"" + file.string() + "\" from its extension (" +
                knownExtensions() + "); give field.type");
    type = format->sceneType;
  }
  if (type == "segy") {
    f.type = FieldDesc::Type::Segy;
    f.file = resolvePath(folder, obj.require("file").string());
    if (auto v = obj.get("value")) {
      const std::string value = v->choice({"raw", "abs", "envelope"});
      f.segyValue = value == "abs"        ? FieldDesc::SegyValue::Abs
                    : value == "envelope" ? FieldDesc::SegyValue::Envelope
                                          : FieldDesc::SegyValue::Raw;
    }
    if (auto s = obj.get("spacing")) {
      f.spacing = s->vec3();
      for (int a = 0; a < 3; ++a)
        if (!(f.spacing[a] > 0)) s->fail("spacings must be > 0");
    }
  } else if (type == "mesh") {
    f.type = FieldDesc::Type::Mesh;
    f.file = resolvePath(folder, obj.require("file").string());
    if (auto a = obj.get("array")) f.array = a->string();
  } else if (type == "nrrd" || type == "vtk" || type == "vti" || type == "mhd") {
    f.type = type == "nrrd"  ? FieldDesc::Type::Nrrd
             : type == "vtk" ? FieldDesc::Type::Vtk
             : type == "vti" ? FieldDesc::Type::Vti
                             : FieldDesc::Type::Mhd;
    f.file = resolvePath(folder, obj.require("file").string());
    if (type == "vtk" || type == "vti")
      if (auto a = obj.get("array")) f.array = a->string();
  } else if (type == "vdb") {
    f.type = FieldDesc::Type::Vdb;
    f.file = resolvePath(folder, obj.require("file").string());
    if (auto g = obj.get("grid")) f.grid = g->string();
  } else if (type == "raw") {
    f.type = FieldDesc::Type::Raw;
    f.file = resolvePath(folder, obj.require("file").string());
    const JsonNode dims = obj.require("dims");
    const auto items = dims.items();
    if (items.size() != 3) dims.fail("expected [Nx, Ny, Nz]");
    for (int a = 0; a < 3; ++a) f.dims[a] = items[a].integer(2, 1 << 20);
    f.sampleType = parseSampleType(obj.require("dtype"));
    if (auto e = obj.get("endian")) f.bigEndian = e->choice({"little", "big"}) == "big";
    if (auto s = obj.get("spacing")) {
      if (s->isNumber()) {
        const double h = s->positive();
        f.spacing = Vec3d(h, h, h);
      } else {
        f.spacing = s->vec3();
        for (int a = 0; a < 3; ++a)
          if (!(f.spacing[a] > 0)) s->fail("spacings must be > 0");
      }
    }
    if (auto o = obj.get("origin")) f.origin = o->vec3();
  } else {
    f.type = FieldDesc::Type::Charges;
    const JsonNode list = obj.require("charges");
    for (const JsonNode& item : list.items()) {
      ObjectReader c(item);
      PointCharge pc;
      pc.position = c.require("position").vec3();
      if (auto q = c.get("charge")) pc.charge = q->number();
      c.finish();
      f.charges.push_back(pc);
    }
    if (f.charges.empty()) list.fail("needs at least one charge");
    if (auto box = obj.get("box")) {
      const auto corners = box->items();
      if (corners.size() != 2) box->fail("expected [[xmin, ymin, zmin], [xmax, ymax, zmax]]");
      f.boxMin = corners[0].vec3();
      f.boxMax = corners[1].vec3();
      for (int a = 0; a < 3; ++a)
        if (!(f.boxMax[a] > f.boxMin[a])) box->fail("box max must exceed min on every axis");
    }
  }
  f.range = parseRange(obj);
  obj.finish();
  return f;
}

CameraDesc parseCamera(const JsonNode& node) {
  ObjectReader obj(node);
  CameraDesc c;
  c.given = true;
  if (auto p = obj.get("projection"))
    c.projection = p->choice({"perspective", "orthographic"}) == "perspective"
                       ? Projection::Perspective
                       : Projection::Orthographic;
  c.eye = obj.require("eye").vec3();
  if (auto t = obj.get("target")) c.target = t->vec3();
  if (auto u = obj.get("up")) c.up = u->vec3();
  if (c.projection == Projection::Perspective) {
    if (auto f = obj.get("fov")) c.fovDegrees = f->number(1e-3, 179);
  } else {
    if (auto h = obj.get("height")) c.height = h->positive();
  }
  const Vec3d forward = c.target - c.eye;
  if (forward.length() == 0) node.fail("eye and target coincide");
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
  std::vector<LightDesc> lights;
  for (const JsonNode& item : node.items()) {
    ObjectReader obj(item);
    LightDesc l;
    l.direction = obj.require("direction").unitVec3();
    if (auto w = obj.get("weight")) l.weight = w->number(0, 1e6);
    obj.finish();
    lights.push_back(l);
  }
  return lights;
}

Property parseProperty(const JsonNode& node) {
  const std::string s = node.choice({"M", "D", "I", "C", "A"});
  return s == "M"   ? Property::M
         : s == "D" ? Property::D
         : s == "I" ? Property::I
         : s == "C" ? Property::C
                    : Property::A;
}

void parseChannel(const JsonNode& node, ChannelDesc& ch, bool isHue) {
  const double maxConstant = isHue ? 360 : 1;
  if (node.isString()) {
    ch.source = ChannelDesc::Source::Property;
    ch.property = parseProperty(node);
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
    ch.property = parseProperty(obj.require("property"));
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
  }
  obj.finish();
}

/// `transform`: {"scale": s | [sx, sy, sz], "rotate": [rx, ry, rz] (degrees, about x then y
/// then z), "translate": [x, y, z]} applied in that order, or {"matrix": 4×4 rows}.
void parseTransform(const JsonNode& node, BoundDesc& b) {
  ObjectReader obj(node);
  using M3 = std::array<double, 9>;
  auto mul = [](const M3& a, const M3& c) {
    M3 r{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) r[3 * i + j] += a[3 * i + k] * c[3 * k + j];
    return r;
  };
  if (auto m = obj.get("matrix")) {
    if (obj.has("scale") || obj.has("rotate") || obj.has("translate"))
      m->fail("give either \"matrix\" or scale/rotate/translate");
    const auto rows = m->items();
    if (rows.size() != 4) m->fail("expected 4 rows of 4 numbers");
    std::vector<std::vector<double>> r;
    for (const auto& row : rows) r.push_back(row.numbers(4));
    if (r[3][0] != 0 || r[3][1] != 0 || r[3][2] != 0 || r[3][3] != 1)
      m->fail("the last row must be [0, 0, 0, 1] (affine transforms only)");
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) b.linear[3 * i + j] = r[i][j];
    b.offset = Vec3d(r[0][3], r[1][3], r[2][3]);
  } else {
    M3 linear{1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (auto sc = obj.get("scale")) {
      Vec3d f;
      if (sc->isNumber()) {
        const double v = sc->number();
        f = Vec3d(v, v, v);
      } else {
        f = sc->vec3();
      }
      for (int a = 0; a < 3; ++a)
        if (f[a] == 0) sc->fail("scale factors must not be zero");
      linear = M3{f[0], 0, 0, 0, f[1], 0, 0, 0, f[2]};
    }
    if (auto rot = obj.get("rotate")) {
      const Vec3d deg = rot->vec3();
      for (int a = 0; a < 3; ++a) {
        const double r = deg[a] * M_PI / 180, c = std::cos(r), s = std::sin(r);
        M3 R = a == 0   ? M3{1, 0, 0, 0, c, -s, 0, s, c}
               : a == 1 ? M3{c, 0, s, 0, 1, 0, -s, 0, c}
                        : M3{c, -s, 0, s, c, 0, 0, 0, 1};
        linear = mul(R, linear);
      }
    }
    if (auto t = obj.get("translate")) b.offset = t->vec3();
    b.linear = linear;
  }
  const auto& l = b.linear;
  const double det = l[0] * (l[4] * l[8] - l[5] * l[7]) - l[1] * (l[3] * l[8] - l[5] * l[6]) +
                     l[2] * (l[3] * l[7] - l[4] * l[6]);
  if (std::abs(det) < 1e-12) node.fail("transform is singular");
  obj.finish();
}

std::vector<BoundDesc> parseBounds(const JsonNode& node, const std::string& folder) {
  std::vector<BoundDesc> bounds;
  for (const JsonNode& item : node.items()) {
    ObjectReader obj(item);
    BoundDesc b;
    b.path = item.path();
    b.file = resolvePath(folder, obj.require("mesh").string());
    if (auto side = obj.get("side")) b.inside = side->choice({"inside", "outside"}) == "inside";
    if (auto t = obj.get("transform")) parseTransform(*t, b);
    if (auto surface = obj.get("surface")) {
      if (surface->json().is_boolean()) {
        b.drawSurface = surface->boolean();
      } else {
        ObjectReader so(*surface);
        b.drawSurface = true;
        if (auto o = so.get("opacity")) b.surfaceOpacity = o->number(0, 1);
        if (auto c = so.get("color")) {
          b.surfaceColor = c->vec3();
          for (int i = 0; i < 3; ++i)
            if (b.surfaceColor[i] < 0 || b.surfaceColor[i] > 1)
              c->fail("colour components must lie in [0, 1]");
        }
        so.finish();
      }
    }
    obj.finish();
    bounds.push_back(b);
  }
  return bounds;
}

std::vector<ClipDesc> parseClips(const JsonNode& node) {
  std::vector<ClipDesc> clips;
  for (const JsonNode& item : node.items()) {
    ObjectReader obj(item);
    ClipDesc c;
    c.point = obj.require("point").vec3();
    c.normal = obj.require("normal").unitVec3();
    obj.finish();
    clips.push_back(c);
  }
  return clips;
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
  if (auto keys = obj.get("keys")) {
    ObjectReader k(*keys);
    for (auto it = keys->json().begin(); it != keys->json().end(); ++it) {
      const JsonNode list = *k.get(it.key());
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

}  // namespace

ColorDesc parseColor(const JsonNode& node) {
  ObjectReader obj(node);
  ColorDesc c;
  if (auto h = obj.get("hue")) parseChannel(*h, c.hue, true);
  if (auto s = obj.get("saturation")) parseChannel(*s, c.saturation, false);
  if (auto v = obj.get("value")) parseChannel(*v, c.value, false);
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

SceneDesc parseScene(const nlohmann::json& scene, const std::string& file) {
  SceneDesc d;
  d.file = file;
  d.folder = fs::path(file).parent_path().string();
  d.source = scene;
  JsonNode root(d.source, "", file);
  ObjectReader obj(root);
  obj.get("description");  // free text, ignored
  if (auto m = obj.get("mode")) {
    const std::string mode = m->choice({"emitter", "threshold", "slice", "xray"});
    d.mode = mode == "emitter"     ? Mode::Emitter
             : mode == "threshold" ? Mode::Threshold
             : mode == "slice"     ? Mode::Slice
                                   : Mode::Xray;
  }
  // The blocks of every mode are read (one scene can switch modes with --set mode=…).
  if (auto t = obj.get("threshold"))
    d.threshold = parseThreshold(*t);
  else if (d.mode == Mode::Threshold)
    throw InputError(file, "threshold", "mode \"threshold\" needs this block");
  if (auto s = obj.get("slices"))
    d.slices = parseSlices(*s);
  else if (d.mode == Mode::Slice)
    throw InputError(file, "slices", "mode \"slice\" needs this block");
  if (auto x = obj.get("xray")) d.xray = parseXray(*x);
  if (auto a = obj.get("animation")) d.animation = parseAnimation(*a);
  if (auto b = obj.get("bounds")) d.bounds = parseBounds(*b, d.folder);
  if (auto c = obj.get("clip")) d.clips = parseClips(*c);
  d.field = parseField(obj.require("field"), d.folder);
  if (auto f = obj.get("fit"))
    d.fit = f->choice({"unit", "none"}) == "unit" ? Fit::Unit : Fit::None;
  if (auto c = obj.get("camera")) d.camera = parseCamera(*c);
  if (auto i = obj.get("image")) d.image = parseImage(*i);
  if (auto l = obj.get("lights")) d.lights = parseLights(*l);
  if (auto m = obj.get("model")) {
    d.model = parseModel(*m, !d.lights.empty());
  } else if (!d.lights.empty()) {
    d.model.phase = PhaseMode::Shaded;
  }
  if (auto c = obj.get("color")) d.color = parseColor(*c);
  if (auto o = obj.get("output")) d.output = resolvePath(d.folder, o->string());
  obj.finish();
  return d;
}

}  // namespace fieldray
