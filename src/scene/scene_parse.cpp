#include "fieldray/scene/scene_parse.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fieldray/io/formats.h"
#include "fieldray/model/attribute_integrator.h"
#include "fieldray/scene/scene_check.h"
#include "fieldray/util/error.h"
#include "scene_blocks.h"

namespace fieldray {
namespace fs = std::filesystem;

void checkJsonNesting(const std::string& text, const std::string& file) {
  JsonScanner scanner;
  for (const char c : text)
    if (scanner.next(c) && scanner.depth() > kMaxJsonDepth)
      throw InputError(file, "",
                       "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
}

nlohmann::json readJsonFile(const std::string& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file, "", "is a directory, not a JSON file");
  if (!fs::is_regular_file(file, ec)) throw InputError(file, "", "cannot open file");
  // A scene is small; /dev/zero or a data file given as a scene must not fill the memory.
  if (fs::file_size(file, ec) > (64u << 20))
    throw InputError(file, "", "larger than 64 MiB: not a scene file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  checkJsonNesting(buffer.str(), file);
  try {
    return nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::exception& e) {
    // nlohmann's message starts with "[json.exception.parse_error.101] parse error at ..."
    // (or out_of_range.406 for a number beyond a double's range)
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw InputError(file, "",
                     "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
}

void colorBlockAsObject(nlohmann::json& scene) {
  if (!scene.contains("color"))
    scene["color"] = {{"look", "auto"}};
  else if (scene["color"].is_string())
    scene["color"] = {{"look", scene["color"]}};
}

void applyOverride(nlohmann::json& scene, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("", "", "--set expects KEY=VALUE, got \"" + assignment + "\"");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  // Each component nests the scene a level deeper, so the key path has the nesting cap of a
  // file (a key of 65,000 components overflowed the stack where the scene was destroyed).
  if (std::count_if(key.begin(), key.end(), [](char c) { return c == '.' || c == '['; }) >=
      kMaxJsonDepth)
    throw InputError("", "",
                     "--set \"" + key.substr(0, 40) + "…\": the key nests deeper than " +
                         std::to_string(kMaxJsonDepth) + " levels");
  try {  // a scene is UTF-8 JSON: refuse bytes that its writer (dump) would throw on later
    (void)nlohmann::json(assignment).dump();
  } catch (const nlohmann::json::type_error&) {
    throw InputError("", "", "--set \"" + key + "\": not valid UTF-8");
  }
  nlohmann::json value;
  checkJsonNesting(text, "");
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    value = text;  // `--set output=out.png` reads as a string
  } catch (const nlohmann::json::exception&) {
    throw InputError("", key, "--set value \"" + text + "\" is out of range");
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
  // ρ = (v − lo)/(hi − lo): a width that overflows, or whose inverse does, maps every value
  // to 0 or NaN.
  if (!std::isfinite(v[1] - v[0]) || !std::isfinite(1 / (v[1] - v[0])))
    node->fail("range is too wide or too narrow: hi − lo and its inverse must be finite doubles");
  return ValueRange{v[0], v[1]};
}

/// `field.transfer`: knots [[v0, ρ0], [v1, ρ1], …], values strictly increasing, ρ in [0, 1].
std::vector<std::pair<double, double>> parseTransfer(const JsonNode& node) {
  std::vector<std::pair<double, double>> knots;
  for (const JsonNode& item : node.items()) {
    const auto knot = item.numbers(2);
    if (!(knot[1] >= 0 && knot[1] <= 1)) item.fail("a knot's density must lie in [0, 1]");
    if (!knots.empty() && !(knot[0] > knots.back().first))
      item.fail("knot values must increase strictly");
    knots.emplace_back(knot[0], knot[1]);
  }
  if (knots.size() < 2) node.fail("a transfer function needs at least two knots [[v, rho], ...]");
  return knots;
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

FieldDesc parseField(const JsonNode& node, const std::string& folder,
                     std::vector<AttributeDesc>* attributes = nullptr);

/// `field.attributes` (docs/design.md §1b): {"name": {"grid": g} | {"array": a} | a field}.
std::vector<AttributeDesc> parseAttributes(const JsonNode& node, const FieldDesc& density,
                                           const std::string& folder) {
  if (!node.isObject())
    node.fail(
        "expected an object of named attributes, {\"temperature\": {\"grid\": \"temperature\"}}");
  std::vector<AttributeDesc> out;
  for (auto it = node.json().begin(); it != node.json().end(); ++it) {
    const JsonNode entry(*it, node.path() + "." + it.key(), node.file());
    const std::string& name = it.key();
    bool valid =
        !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_');
    for (char c : name) valid &= std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    if (!valid || name.size() > kMaxAttributeName) {
      // Named by the attributes block: the key itself may hold a NUL or be thousands long.
      std::string shown;
      for (char c : name.substr(0, 40))
        shown += std::isprint(static_cast<unsigned char>(c)) ? std::string(1, c) : "?";
      const std::string why =
          valid ? "a name is at most " + std::to_string(kMaxAttributeName) +
                      " characters (an EXR channel name, NAME.peak, holds at most 255 bytes)"
                : std::string(
                      "an attribute's name is a letter or _ then letters, digits or _ "
                      "(its properties are name.peak and name.mean)");
      // A short, printable key names its own path; another is named by the block.
      if (shown == name) entry.fail(why);
      node.fail("attribute \"" + shown + (name.size() > 40 ? "…" : "") + "\": " + why);
    }
    if (out.size() == std::size_t(kMaxAttributes))
      entry.fail("at most " + std::to_string(kMaxAttributes) + " attributes");
    if (!entry.isObject())
      entry.fail("expected {\"grid\": …}, {\"array\": …} or a field description");
    AttributeDesc a;
    a.name = name;
    const auto& value = entry.json();
    const bool grid = value.contains("grid") && !value.contains("type");
    const bool array = value.contains("array") && !value.contains("type");
    if (grid || array) {
      ObjectReader obj(entry);
      a.field = density;
      a.field.range.reset();
      a.field.transfer.clear();
      if (grid) {
        const JsonNode g = obj.require("grid");
        if (density.type != FieldDesc::Type::Vdb)
          g.fail(
              "\"grid\" names another grid of the density's VDB file, and field.file is not "
              "a VDB: give a whole field description (type, file, …)");
        a.field.grid = g.string();
        if (a.field.grid.empty()) g.fail("expected a grid name");
      } else {
        const JsonNode arr = obj.require("array");
        const bool arrays = density.type == FieldDesc::Type::Mesh ||
                            density.type == FieldDesc::Type::Vtk ||
                            density.type == FieldDesc::Type::Vti;
        if (!arrays)
          arr.fail(
              "\"array\" names another array of the density's mesh or VTK file, and "
              "field.file has no named arrays: give a whole field description");
        a.field.array = arr.string();
        if (a.field.array.empty()) arr.fail("expected an array name");
      }
      obj.finish();
    } else {
      a.field = parseField(entry, folder);
      if (a.field.range || !a.field.transfer.empty())
        entry.fail(
            "an attribute is read from its raw values: \"range\" and \"transfer\" "
            "belong to the density field");
    }
    a.field.path = entry.path();
    out.push_back(std::move(a));
  }
  return out;
}

FieldDesc parseField(const JsonNode& node, const std::string& folder,
                     std::vector<AttributeDesc>* attributes) {
  ObjectReader obj(node);
  FieldDesc f;
  f.path = node.path();
  std::string type = obj.require("type").choice({"vdb", "raw", "charges", "nrrd", "vtk", "vti",
                                                 "segy", "mhd", "nifti", "dicom", "mesh", "auto"});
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
    if (auto s = obj.get("spacing")) {
      f.spacing = s->vec3();
      f.spacingGiven = true;
      for (int a = 0; a < 3; ++a)
        if (!(f.spacing[a] > 0)) s->fail("spacings must be > 0");
    }
  } else if (type == "mesh") {
    f.type = FieldDesc::Type::Mesh;
    f.file = resolvePath(folder, obj.require("file").string());
    if (auto a = obj.get("array")) f.array = a->string();
  } else if (type == "nrrd" || type == "vtk" || type == "vti" || type == "mhd" || type == "nifti" ||
             type == "dicom") {
    f.type = type == "nrrd"    ? FieldDesc::Type::Nrrd
             : type == "vtk"   ? FieldDesc::Type::Vtk
             : type == "vti"   ? FieldDesc::Type::Vti
             : type == "nifti" ? FieldDesc::Type::Nifti
             : type == "dicom" ? FieldDesc::Type::Dicom
                               : FieldDesc::Type::Mhd;
    f.file = resolvePath(folder, obj.require("file").string());
    if (type == "vtk" || type == "vti")
      if (auto a = obj.get("array")) f.array = a->string();
    if (type == "dicom")
      if (auto s = obj.get("series"))
        f.series = s->isNumber() ? std::to_string(s->integer(0, 1 << 30)) : s->string();
  } else if (type == "vdb") {
    f.type = FieldDesc::Type::Vdb;
    f.file = resolvePath(folder, obj.require("file").string());
    if (auto g = obj.get("grid")) f.grid = g->string();
    if (auto s = obj.get("storage")) f.denseVdb = s->choice({"sparse", "dense"}) == "dense";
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
  if (auto v = f.type == FieldDesc::Type::Charges ? std::nullopt : obj.get("value")) {
    // What of the values is ρ's: a file's field only (the charges' potential is analytic).
    std::vector<std::string> choices = {"raw", "abs", "auto"};
    if (f.type == FieldDesc::Type::Segy) choices.push_back("envelope");
    const std::string value = v->choice(choices);
    f.value = value == "abs"        ? FieldDesc::Value::Abs
              : value == "envelope" ? FieldDesc::Value::Envelope
              : value == "auto"     ? FieldDesc::Value::Auto
                                    : FieldDesc::Value::Raw;
  }
  if (auto fr = obj.get("frame")) {
    // The frame the data's world is in, when the file does not say or says wrong.
    std::vector<std::string> names;
    for (WorldFrame w : kWorldFrames) names.push_back(worldFrameName(w));
    f.frame = worldFrameNamed(fr->choice(names));
  }
  f.range = parseRange(obj);
  if (auto t = obj.get("transfer")) {
    if (f.range) t->fail("give either \"range\" or \"transfer\", not both");
    f.transfer = parseTransfer(*t);
  }
  if (auto a = obj.get("attributes")) {
    if (!attributes) a->fail("an attribute's field has no attributes of its own");
    *attributes = parseAttributes(*a, f, folder);
  }
  obj.finish();
  return f;
}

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
    if (auto space = obj.get("space"))
      b.space = space->choice({"data", "fitted"}) == "data" ? Space::Data : Space::Fitted;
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

}  // namespace

SceneDesc parseScene(const nlohmann::json& scene, const std::string& file) {
  using namespace scene_blocks;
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
  d.field = parseField(obj.require("field"), d.folder, &d.attributes);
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
  if (auto c = obj.get("color"))
    d.color = parseColor(*c);
  else
    d.color.look = ColorDesc::Look::Auto;  // docs/design.md §3: a look chosen from the data
  if (auto o = obj.get("output")) d.output = resolvePath(d.folder, o->string());
  obj.finish();
  checkSceneDesc(d);  // what the blocks made, as Session::render checks what it is given
  return d;
}

}  // namespace fieldray
