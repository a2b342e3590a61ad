#include "fieldray/session/session.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "fieldray/color/auto_look.h"
#include "fieldray/io/formats.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/io/vdb/vdb_module.h"
#include "fieldray/scene/scene_check.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/film.h"
#include "fieldray/trace/tile_integrator.h"
#include "fieldray/util/error.h"

namespace fieldray {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

void applyShorthands(json& scene, const Shorthands& s) {
  if (!s.size.empty()) {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(s.size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X'))
      throw InputError("", "--size", "expected WxH, e.g. 800x600, got \"" + s.size + "\"");
    scene["image"]["width"] = w;
    scene["image"]["height"] = h;
    if (scene["image"].is_object()) scene["image"].erase("aspect");  // the size given is kept
  }
  if (!s.view.empty()) {
    if (!scene.contains("camera") || !scene["camera"].is_object() ||
        scene["camera"].contains("eye"))
      scene["camera"] = json::object();  // the view replaces a placed camera
    scene["camera"]["view"] = s.view;
  }
  if (!s.zoom.empty()) {
    char* end = nullptr;
    const double zoom = std::strtod(s.zoom.c_str(), &end);
    // A decimal number only: strtod also reads hexadecimal (0x10 was taken as 16).
    const bool decimal = s.zoom.find_first_not_of("0123456789.eE+-") == std::string::npos;
    if (!decimal || end == s.zoom.c_str() || *end != 0 || !(zoom >= 1e-3 && zoom <= 1e3))
      throw InputError("", "--zoom",
                       "expected a magnification in [0.001, 1000], got \"" + s.zoom + "\"");
    if (!scene.contains("camera") || !scene["camera"].is_object())
      scene["camera"] = {{"view", "auto"}};  // no camera: the framing one, magnified
    scene["camera"]["zoom"] = zoom;
  }
}

/// The field block without its view keys: what decides the load.
json dataPart(json field) {
  if (field.is_object())
    for (const char* viewKey : kFieldViewKeys) field.erase(viewKey);
  return field;
}

/// A copy of a field given in memory (a grid of arrays or a tet mesh): each load fits its own.
Field copyOf(const Field& given) {
  if (const auto* grid = std::get_if<GridField>(&given)) return *grid;
  if (const auto* mesh = std::get_if<TetMeshField>(&given)) return *mesh;
  if (const auto* charges = std::get_if<ChargesField>(&given)) return *charges;
  throw std::logic_error("a sparse grid cannot be given in memory");
}

}  // namespace

json Session::quickLookScene(const std::string& dataFile) {
  std::error_code ec;
  if (std::filesystem::is_directory(dataFile, ec) && !formatOfFile(dataFile))
    throw InputError(dataFile, "", "is a directory, not a scene, a field file or a DICOM series");
  // Absolute, so that a saved scene (--save-scene, the viewer's export) renders from anywhere.
  const std::string absolute = std::filesystem::absolute(dataFile, ec).lexically_normal().string();
  json field = {{"type", "auto"}, {"file", ec ? dataFile : absolute}};
  // A signed amplitude is seen by its strength, as interpreters look at it: the peak of the
  // raw values is biased towards whichever sign is larger. A seismic cube by its envelope,
  // anything else by its magnitude when it is one (signedAmplitude: not a CT's HU).
  const auto format = formatOfFile(dataFile);
  field["value"] = format && format->format == DataFormat::Segy ? "envelope" : "auto";
  json scene = {{"description", "quick look at " + dataFile + " (fieldray render FILE)"},
                {"field", field},
                {"camera", {{"view", "auto"}}},
                {"image", {{"aspect", "data"}}}};
  // A level set is a surface: its quick look shows it, lit, where its fog volume (1 inside, a
  // ramp across the inner half of the band) crosses one half, as Houdini draws an SDF.
  if (format && format->format == DataFormat::Vdb) {
    std::string grid;
    bool levelSet = false;
    throwIfFailed(vdbModule().defaultGrid(dataFile, grid, levelSet));
    if (levelSet) {
      scene["mode"] = "threshold";
      scene["threshold"] = {{"value", 0.5}};
    }
  }
  return scene;
}

std::unique_ptr<Session> Session::open(const std::string& path) {
  const bool quickLook = lowerExtension(path) != ".json" && formatOfFile(path);
  // Neither a data file by its name nor a scene by its first character: say what it is rather
  // than "invalid JSON" (a surface mesh, a manifest).
  if (!quickLook && lowerExtension(path) != ".json") {
    if (isSurfaceMeshFile(path))
      throw InputError(path, "",
                       "is a surface mesh, not a field or a scene: it can bound a field "
                       "(\"bounds\": [{\"mesh\": \"" +
                           std::filesystem::path(path).filename().string() + "\"}])");
    std::ifstream in(path, std::ios::binary);
    char first = 0;
    while (in.get(first) && std::isspace(static_cast<unsigned char>(first))) {
    }
    if (in && first != '{')
      throw InputError(
          path, "",
          "is neither a scene (.json) nor a data file fieldray reads (" + knownExtensions() + ")");
  }
  auto s = fromJson(quickLook ? quickLookScene(path) : readJsonFile(path), path);
  s->quickLook_ = quickLook;
  return s;
}

std::unique_ptr<Session> Session::fromJson(json scene, std::string file) {
  std::unique_ptr<Session> s(new Session);
  if (!scene.is_object()) throw InputError(file, "", "a scene is a JSON object");
  s->scene_ = std::move(scene);
  s->file_ = std::move(file);
  return s;
}

std::unique_ptr<Session> Session::fromField(json scene, std::string file, Field field,
                                            std::vector<Field> attributes) {
  auto s = fromJson(std::move(scene), std::move(file));
  s->given_ = std::make_shared<const Field>(std::move(field));
  s->givenAttributes_ = std::make_shared<const std::vector<Field>>(std::move(attributes));
  return s;
}

json Session::withOverrides(const json& patch, const std::vector<std::string>& assignments,
                            const Shorthands& shorthands) const {
  json scene = scene_;
  // A look by name (or none: the automatic look) stays the look when keys are set on the
  // block, so that `--set color.map=magma` changes only the map (as `fieldray color` does).
  const bool noBlock = !scene.contains("color");
  colorBlockAsObject(scene);
  if (!patch.is_null() && !patch.is_object())
    throw InputError(
        file_, "", "a patch is a JSON object of scene keys, not " + std::string(patch.type_name()));
  if (!patch.is_null()) scene.merge_patch(patch);
  try {
    applyShorthands(scene, shorthands);
    for (const std::string& assignment : assignments) applyOverride(scene, assignment);
  } catch (const InputError& e) {
    throw InputError(file_, e.jsonPath(), e.message());
  }
  if (noBlock && scene.value("color", json()) == json{{"look", "auto"}})
    scene.erase("color");  // nothing was set on it: the scene stays as it was written
  if (given_ && dataPart(scene.value("field", json())) != dataPart(scene_["field"]))
    throw InputError(file_, "field",
                     "a scene made from arrays keeps its field; only field.range and "
                     "field.transfer may change");
  return scene;
}

std::shared_ptr<const SceneData> Session::data(const SceneDesc& desc,
                                               std::vector<std::string>* warnings, bool* loaded,
                                               const Loader& load) {
  const std::string key = dataKey(desc);
  std::lock_guard<std::mutex> lock(mutex_);
  const bool reuse = data_ && !key.empty() && data_->key == key;
  if (!reuse) {
    data_.reset();  // the old load's memory is free before the new one is made
    if (load)
      data_ = load(desc);
    else if (given_) {
      std::vector<Field> attributes;  // copies share borrowed samples
      for (const Field& a : *givenAttributes_) attributes.push_back(copyOf(a));
      data_ = buildSceneData(desc, copyOf(*given_), std::move(attributes));
    } else
      data_ = loadSceneData(desc);
    if (warnings) warnings->insert(warnings->end(), data_->warnings.begin(), data_->warnings.end());
  }
  if (loaded) *loaded = !reuse;
  return data_;
}

namespace {

/// The view of desc over `data`; the framing looks report progress too, so an interrupt stops
/// them as it stops the render.
View framedView(const SceneData& data, const SceneDesc& desc, const ProgressFn& progress) {
  return makeView(data, desc,
                  [&](const View& look) { return renderOpacity(data, look, progress); });
}

}  // namespace

View Session::view(const SceneDesc& desc, const ProgressFn& progress,
                   std::vector<std::string>* warnings, bool* loaded) {
  checkSceneDesc(desc);  // a description edited after parse() meets the parser's limits
  return framedView(*data(desc, warnings, loaded), desc, progress);
}

Rendering Session::render(const SceneDesc& desc, const ProgressFn& progress, RenderOutput output,
                          const ViewCheck& check) {
  Rendering out;
  const auto t0 = Clock::now();
  checkSceneDesc(desc);  // a description edited after parse() meets the parser's limits
  // One fetch of the data for the view and the render: another thread's load in between must
  // not give the render other data than its view was made of.
  const std::shared_ptr<const SceneData> loaded = data(desc, &out.warnings, &out.loaded);
  out.view = framedView(*loaded, desc, progress);
  const View& v = out.view;
  if (check) check(*loaded, v);
  out.warnings.insert(out.warnings.end(), v.warnings.begin(), v.warnings.end());
  out.mode = v.mode;
  const auto t1 = Clock::now();
  if (output == RenderOutput::Properties && (v.mode == Mode::Emitter || v.mode == Mode::Xray)) {
    Film film = renderFilm(*loaded, v, *makeEmitterIntegrator(), progress, &out.stats);
    const PropertyImage p = propertiesFromFilm(film);
    if (v.color.look == ColorDesc::Look::Auto)
      out.look = resolveLook(v.color, p, legendUnitsOf(*loaded, v));
    out.image.width = p.width;
    out.image.height = p.height;
    for (const NamedChannel& c : propertyChannels(p)) out.image.channels.emplace_back(c.name, *c.values);
  } else {
    out.image = renderImage(*loaded, v, progress, &out.stats);
  }
  out.loadSeconds = seconds(t1 - t0);
  out.renderSeconds = seconds(Clock::now() - t1);
  if (std::string empty = emptyImageWarning(desc, out.image); !empty.empty())
    out.warnings.push_back(std::move(empty));
  for (const std::string& w : out.image.warnings) out.warnings.push_back(desc.file + ": " + w);
  return out;
}

nlohmann::json effectiveScene(nlohmann::json scene, const Rendering& rendering) {
  const View& view = rendering.view;
  scene["camera"] = placedCameraJson(view.camera);
  scene["image"] = {{"width", view.image.width}, {"height", view.image.height}};
  nlohmann::json& model = scene["model"];
  model["tau"] = view.model.tau;
  model["gamma"] = view.model.gamma;
  model["step"] = view.model.step;
  if (!view.normalization.isTransfer())
    scene["field"]["range"] = {view.normalization.lo, view.normalization.hi()};
  for (const auto& [key, value] : rendering.image.metadata)
    if (key == "fieldray:color") scene["color"] = nlohmann::json::parse(value);
  return scene;
}

std::string emptyImageWarning(const SceneDesc& desc, const RenderedImage& image) {
  if (desc.mode != Mode::Emitter && desc.mode != Mode::Xray) return "";
  for (const auto& [name, values] : image.channels)
    if (name == "A" && std::none_of(values.begin(), values.end(), [](float a) { return a > 0; }))
      return desc.file +
             ": no pixel sees any density (check field.range, the camera, clip planes and bounds)";
  return "";
}

}  // namespace fieldray
