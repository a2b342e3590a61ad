#include "fieldray/viewer/view_session.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fieldray/color/auto_look.h"
#include "fieldray/color/named_maps.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"
#include "value_histogram.h"

namespace fieldray {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// The top-level keys a page may patch: everything that makes a view, nothing that names a
/// file or changes what is loaded (docs/design.md §5). `field` is checked key by key.
constexpr const char* kPatchableKeys[] = {"camera", "image", "model", "mode",   "threshold",
                                          "slices", "xray",  "clip",  "lights", "color"};
/// The largest image a page may ask for (pixels), so a request cannot exhaust memory.
constexpr double kMaxPixels = 4096.0 * 4096.0;

void checkPatch(const json& patch, const std::string& file, bool colorOnly) {
  if (!patch.is_object()) throw InputError(file, "", "a view patch is a JSON object");
  for (const auto& item : patch.items()) {
    const std::string& key = item.key();  // names, not bindings: lambdas capture them (C++17)
    const json& value = item.value();
    if (colorOnly) {
      if (key != "color")
        throw InputError(file, key, "a property image changes only its \"color\" block here");
      continue;
    }
    if (key == "field") {
      if (!value.is_object())
        throw InputError(file, "field", "only field.range and field.transfer change here");
      for (const auto& fieldItem : value.items())
        if (const std::string& fieldKey = fieldItem.key();
            std::none_of(std::begin(kFieldViewKeys), std::end(kFieldViewKeys),
                         [&](const char* k) { return fieldKey == k; }))
          throw InputError(file, "field." + fieldKey,
                           "a data-bearing key: the viewer changes view keys only");
      continue;
    }
    if (std::none_of(std::begin(kPatchableKeys), std::end(kPatchableKeys),
                     [&](const char* k) { return key == k; }))
      throw InputError(file, key, "not a view key: the viewer changes view keys only");
  }
}

/// The page's colour block: every key spelled out, so its controls have something to show
/// until an automatic look ("look": "auto") is replaced by the one the first frame chose.
json pageColor(const ColorDesc& c) {
  ColorDesc full = c;
  full.look = ColorDesc::Look::Paper;
  json out = colorToJson(full);
  if (c.look == ColorDesc::Look::Auto) out["look"] = "auto";
  return out;
}

json mapTables() {
  json maps = json::object();
  for (int i = 0; i < kNamedMapCount; ++i) {
    const NamedMap map = NamedMap(i);
    const char* name = namedMapName(map);
    if (map == NamedMap::Hsv) {
      maps[name] = nullptr;  // the hue ramp, not a table
      continue;
    }
    const MapTable table = mapTable(map);
    json knots = json::array();
    for (int k = 0; k < table.count; ++k)
      knots.push_back({table.rgb[k][0], table.rgb[k][1], table.rgb[k][2]});
    maps[name] = std::move(knots);
  }
  return maps;
}

json unitsJson(const LegendUnits& u) {
  return {{"fieldLo", u.fieldLo},     {"fieldHi", u.fieldHi},
          {"transfer", u.transfer},   {"worldPerFitted", u.worldPerFitted},
          {"fieldName", u.fieldName}, {"fieldUnits", u.fieldUnits}};
}

/// Reads a whole file (an export just written into the session's private folder).
std::string readWholeFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

/// The most lights and transfer knots one request may carry, and the most work it may ask
/// for: pixels × lattice samples along the extent's diagonal × (1 + lights), about a minute
/// of two cores. A page (any page the user opens can reach the server) must not be able to
/// start a render of days; `fieldray render` has no such bound.
constexpr std::size_t kMaxLights = 64;
constexpr std::size_t kMaxKnots = 1024;
constexpr double kMaxRequestWork = 2e10;

void checkRequestWork(const SceneData& data, const View& view, const std::string& file) {
  if (view.lights.size() > kMaxLights)
    throw InputError(file, "lights",
                     "at most " + std::to_string(kMaxLights) + " lights in the viewer, not " +
                         std::to_string(view.lights.size()));
  if (view.normalization.knotValue.size() > kMaxKnots)
    throw InputError(file, "field.transfer",
                     "at most " + std::to_string(kMaxKnots) + " knots in the viewer, not " +
                         std::to_string(view.normalization.knotValue.size()));
  const double pixels = double(view.image.width) * view.image.height;
  const double perRay = (data.extentMax - data.extentMin).length() / view.step + 2;
  const double work = pixels * perRay * double(1 + view.lights.size());
  if (!(work <= kMaxRequestWork)) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "this view asks for %.3g samples (pixels × samples per ray × (1 + lights)), "
                  "over the viewer's %.0e per request: a coarser step or a smaller image, or "
                  "fieldray render",
                  work, kMaxRequestWork);
    throw InputError(file, "model.step", text);
  }
}

/// The bound above as the session's check of a view before it renders.
ViewCheck checkRequestWork(const std::string& file) {
  return [file](const SceneData& data, const View& view) { checkRequestWork(data, view, file); };
}

/// Polls `cancelled` (a system call: the client's socket) at most every 10 ms, from whichever
/// thread's ray comes due; the render stops with RenderCancelled when it answers true.
ProgressFn cancellation(const std::function<bool()>& cancelled) {
  if (!cancelled) return {};
  using Clock = std::chrono::steady_clock;
  auto due = std::make_shared<std::atomic<Clock::rep>>(0);
  return [cancelled, due](double) {
    const Clock::rep now = Clock::now().time_since_epoch().count();
    Clock::rep next = due->load(std::memory_order_relaxed);
    if (now < next) return;
    const Clock::rep later =
        now + std::chrono::duration_cast<Clock::duration>(std::chrono::milliseconds(10)).count();
    if (!due->compare_exchange_strong(next, later)) return;  // another thread polls this time
    if (cancelled()) throw RenderCancelled{};  // TBB cancels the other tiles
  };
}

void checkImageSize(const SceneDesc& desc, const std::string& file) {
  if (double(desc.image.width) * desc.image.height > kMaxPixels)
    throw InputError(file, "image", "at most 4096 × 4096 pixels in the viewer");
}

}  // namespace

std::string ViewFrame::encode() const {
  const std::size_t n = header["width"].get<std::size_t>() * header["height"].get<std::size_t>();
  const json& names = header["channels"];
  // The property channels, zero outside the mask by its definition.
  std::vector<bool> sparse(channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c)
    sparse[c] = std::find(std::begin(kPropertyChannels), std::end(kPropertyChannels),
                          names[c].get<std::string>()) != std::end(kPropertyChannels);
  std::vector<unsigned char> mask((n + 7) / 8 + (4 - (n + 7) / 8 % 4) % 4, 0);
  std::size_t covered = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool any = false;
    for (std::size_t c = 0; c < channels.size(); ++c)
      any = any || (sparse[c] && (*channels[c])[i] != 0);
    if (any) mask[i / 8] |= static_cast<unsigned char>(1u << (i % 8)), ++covered;
  }
  json full = header;
  full["covered"] = covered;
  full["sparse"] = json::array();
  for (std::size_t c = 0; c < channels.size(); ++c)
    if (sparse[c]) full["sparse"].push_back(names[c]);
  std::string text = full.dump(-1, ' ', false, json::error_handler_t::replace);
  text.append((4 - text.size() % 4) % 4, ' ');

  std::string out;
  out.reserve(8 + text.size() + mask.size() + 4 * n * channels.size());
  out += "FRF1";
  const std::uint32_t length = std::uint32_t(text.size());
  for (int b = 0; b < 4; ++b) out += static_cast<char>(length >> (8 * b) & 0xff);
  out += text;
  out.append(reinterpret_cast<const char*>(mask.data()), mask.size());
  // The page reads Float32Arrays in the host's order; x86 and every browser host are little
  // endian.
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const std::vector<float>& values = *channels[c];
    if (!sparse[c]) {
      out.append(reinterpret_cast<const char*>(values.data()), n * sizeof(float));
      continue;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (mask[i / 8] >> (i % 8) & 1)
        out.append(reinterpret_cast<const char*>(&values[i]), sizeof(float));
  }
  return out;
}

std::unique_ptr<ViewSession> ViewSession::open(std::unique_ptr<Session> session) {
  std::unique_ptr<ViewSession> s(new ViewSession);
  s->scene_ = session->scene();
  s->file_ = session->file();
  const SceneDesc desc = session->parse(s->scene_);
  checkImageSize(desc, s->file_);
  session->data(desc, &s->loadWarnings_);  // loaded now; views never change a data key
  s->session_ = std::move(session);
  return s;
}

std::unique_ptr<ViewSession> ViewSession::openScene(const json& scene, const std::string& file) {
  return open(Session::fromJson(scene, file));
}

std::unique_ptr<ViewSession> ViewSession::openProperties(const std::string& exrFile) {
  std::unique_ptr<ViewSession> s(new ViewSession);
  s->saved_ = std::make_unique<SavedProperties>(readSavedProperties(exrFile));
  s->scene_ = s->saved_->scene;
  s->file_ = exrFile;
  return s;
}

json ViewSession::patchedScene(const json& patch) const {
  checkPatch(patch, file_, propertiesOnly());
  // The page sends its whole colour block, every key spelled out: it replaces the scene's. A
  // merge would keep a key the page dropped (a channel's percentile after "image min–max").
  json rest = patch;
  const json block = rest.value("color", json());
  rest.erase("color");
  json scene;
  if (propertiesOnly()) {
    scene = scene_;
    scene.merge_patch(rest);
  } else {
    // The session's own override merge: the same scene `fieldray render --set` would make.
    scene = session_->withOverrides(rest);
  }
  if (!block.is_null())
    scene["color"] = block;
  else if (patch.is_object() && patch.contains("color"))
    scene.erase("color");  // "color": null removes the block, as a merge patch does
  if (propertiesOnly())
    recolor(saved_->properties, scene, file_, {});  // parses the colour block
  else
    checkImageSize(session_->parse(scene), file_);
  return scene;
}

json ViewSession::exportScene(const json& patch) const {
  json scene = patchedScene(patch);
  scene.erase("output");
  if (propertiesOnly()) return scene;
  const SceneDesc desc = parseScene(scene, file_);
  if (!desc.field.file.empty())  // analytic fields (charges) name no file
    scene["field"]["file"] = fs::absolute(desc.field.file).lexically_normal().string();
  for (std::size_t i = 0; i < desc.bounds.size(); ++i)
    scene["bounds"][i]["mesh"] = fs::absolute(desc.bounds[i].file).lexically_normal().string();
  return scene;
}

json ViewSession::info() const {
  json out = {{"kind", propertiesOnly() ? "properties" : "scene"},
              {"file", file_},
              {"scene", scene_},
              {"maps", mapTables()}};
  const SceneDesc desc = parseScene(scene_, file_);
  // The attributes' properties (docs/design.md §1b), which may drive a colour channel too.
  // The properties (model/properties.h): the page's menus, captions and units come from them.
  out["properties"] = json::array();
  for (const PropertyInfo& p : kProperties)
    out["properties"].push_back({{"name", p.name},
                                 {"label", p.label},
                                 {"caption", p.caption},
                                 {"unit", p.unit == PropertyUnit::Density  ? "density"
                                          : p.unit == PropertyUnit::Length ? "length"
                                                                           : "plain"}});
  out["attributes"] = json::array();
  std::vector<std::string> names;
  if (propertiesOnly())
    for (const AttributeChannels& a : saved_->properties.attributes) names.push_back(a.name);
  else
    for (const AttributeDesc& a : desc.attributes) names.push_back(a.name);
  for (const std::string& name : names)
    for (bool mean : {false, true}) out["attributes"].push_back(attributeChannel(name, mean));
  out["mode"] = modeName(desc.mode);
  out["model"] = {{"tau", desc.model.tau}, {"gamma", desc.model.gamma}, {"step", desc.model.step}};
  if (propertiesOnly()) {
    out["color"] = pageColor(desc.color);
    out["units"] = unitsJson(legendUnitsOf(saved_->kept, desc));
    out["width"] = saved_->properties.width;
    out["height"] = saved_->properties.height;
    return out;
  }
  const std::shared_ptr<const SceneData> data = session_->data(desc);
  const View view = session_->view(desc);  // framed as `fieldray render` frames it
  out["camera"] = placedCameraJson(view.camera);
  out["color"] = pageColor(view.color);
  out["units"] = unitsJson(legendUnitsOf(*data, view));  // a frame's, before the first frame
  out["width"] = view.image.width;
  out["height"] = view.image.height;
  out["range"] = {view.normalization.lo, view.normalization.hi()};
  // The page's range and transfer editor draws the data's distribution (value_histogram.h).
  const ValueHistogram histogram = valueHistogram(*data);
  out["histogram"] = {{"lo", histogram.lo}, {"hi", histogram.hi}, {"counts", histogram.counts}};
  if (!desc.field.transfer.empty()) {
    out["transfer"] = json::array();
    for (const auto& [v, rho] : desc.field.transfer) out["transfer"].push_back({v, rho});
  }
  const double s = data->fitScale;
  out["extent"] = {{"fitted", {vec3Json(data->extentMin), vec3Json(data->extentMax)}},
                   {"data",
                    {vec3Json(data->extentMin / s + data->fitCentre),
                     vec3Json(data->extentMax / s + data->fitCentre)}}};
  return out;
}

ViewFrame ViewSession::render(const json& patch, const std::function<bool()>& cancelled) const {
  const json scene = patchedScene(patch);
  const SceneDesc desc = parseScene(scene, file_);
  ViewFrame frame;
  json names = json::array();
  if (propertiesOnly()) {
    const PropertyImage& p = saved_->properties;
    // Every channel the file holds, its attributes' too: a colour block may name T.peak.
    for (const NamedChannel& c : propertyChannels(p)) {
      names.push_back(c.name);
      frame.channels.push_back(c.values);
    }
    const LegendUnits units = legendUnitsOf(saved_->kept, desc);
    frame.header = {{"width", p.width},
                    {"height", p.height},
                    {"mode", modeName(desc.mode)},
                    {"units", unitsJson(units)}};
    if (desc.color.look == ColorDesc::Look::Auto)
      frame.header["color"] = colorToJson(resolveLook(desc.color, p, units));
  } else {
    // Threshold and slice images are shaded by the server; the page shows their RGB as is.
    // The emitter's and the x-ray's colour is the page's: their properties are all it needs.
    SceneDesc pageDesc = desc;
    pageDesc.color.legend = false;  // the page draws its own legend beside the canvas
    Rendering r = session_->render(pageDesc, cancellation(cancelled), RenderOutput::Properties,
                                   checkRequestWork(file_));
    const LegendUnits units = legendUnitsOf(*session_->data(desc), r.view);
    for (auto& [name, values] : r.image.channels) {
      names.push_back(name);
      frame.owned.push_back(std::move(values));
    }
    if (!r.image.rgb.empty()) {  // shaded by the server
      const std::size_t n = std::size_t(r.image.width) * r.image.height;
      for (int c = 0; c < 3; ++c) {
        std::vector<float> plane(n);
        for (std::size_t i = 0; i < n; ++i) plane[i] = r.image.rgb[3 * i + c];
        names.push_back(std::string(1, "RGB"[c]));
        frame.owned.push_back(std::move(plane));
      }
    }
    for (const auto& values : frame.owned) frame.channels.push_back(&values);
    // What the command line would print for this view: the load's (once, when the viewer
    // opened), the view's, an empty image's and the colour phase's.
    std::vector<std::string> frameWarnings = loadWarnings_;
    frameWarnings.insert(frameWarnings.end(), r.warnings.begin(), r.warnings.end());
    frame.header = {{"width", r.image.width},   {"height", r.image.height},
                    {"mode", modeName(r.mode)}, {"camera", placedCameraJson(r.view.camera)},
                    {"units", unitsJson(units)}, {"warnings", frameWarnings}};
    if (r.look) frame.header["color"] = colorToJson(*r.look);
  }
  frame.header["channels"] = names;
  return frame;
}

std::string ViewSession::exportImage(const json& patch, const std::string& format,
                                     const std::function<bool()>& cancelled) const {
  if (format != "png" && format != "exr")
    throw InputError(file_, "", "export format is png or exr, not \"" + format + "\"");
  // Into the session's own folder (mode 0700): no other user can plant a link at the name.
  const fs::path out =
      fs::path(exportFolder_.path()) / ("export-" + std::to_string(++exports_) + "." + format);
  if (propertiesOnly()) {
    const json scene = patchedScene(patch);
    ColoredImage colored = recolor(saved_->properties, scene, file_, saved_->kept);
    const PropertyImage& p = saved_->properties;
    writeImages({out.string()}, p.width, p.height, colored.rgb, propertyChannels(p),
                colored.metadata);
  } else {
    // The patched scene, not exportScene's: its absolute paths would change the data key and
    // reload the data (the picture is the same).
    const SceneDesc desc = session_->parse(patchedScene(patch));
    writeRendered(session_->render(desc, cancellation(cancelled), RenderOutput::Image,
                                   checkRequestWork(file_))
                      .image,
                  {out.string()});
  }
  std::string bytes = readWholeFile(out);
  std::error_code ec;
  fs::remove(out, ec);
  return bytes;
}

}  // namespace fieldray
