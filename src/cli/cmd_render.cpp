// `fieldray render`: one scene, or every frame of its animation, in the scene's mode.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "commands.h"
#include "fieldray/io/formats.h"
#include "fieldray/scene/animation.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/util/error.h"
#include "render_image.h"

namespace fieldray::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

/// Percent done, time spent (the load included) and an estimate of the time left, on stderr,
/// only on a terminal and only once a render takes longer than 0.5 s.
class ProgressReporter {
 public:
  ProgressReporter(bool enabled, Clock::time_point loadStart)
      : enabled_(enabled), loadStart_(loadStart), start_(Clock::now()) {}
  ~ProgressReporter() {
    if (shown_)
      std::fprintf(stderr, "\rfieldray: rendering 100%%, %.1f s%30s\n",
                   seconds(Clock::now() - loadStart_), "");
  }
  void operator()(double fraction) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const int percent = int(fraction * 100);
    const auto now = Clock::now();
    if (percent == lastPercent_ || now - start_ < std::chrono::milliseconds(500)) return;
    lastPercent_ = percent;
    shown_ = true;
    const double rendering = seconds(now - start_);
    const double left = fraction > 0 ? rendering * (1 - fraction) / fraction : 0;
    std::fprintf(stderr, "\rfieldray: rendering %3d%%, %.1f s, about %.1f s left   ", percent,
                 seconds(now - loadStart_), left);
  }

 private:
  bool enabled_, shown_ = false;
  int lastPercent_ = -1;
  Clock::time_point loadStart_, start_;
  std::mutex mutex_;
};

/// The scene as rendered, pretty-printed; written beside the target and renamed, so a failed
/// write leaves no partial file.
void writeSceneFile(const std::string& path, const nlohmann::json& scene) {
  if (lowerExtension(path) != ".json")
    throw InputError(path, "", "--save-scene writes a .json file");
  const std::filesystem::path target(path), temp = target.string() + ".tmp";
  {
    std::ofstream out(temp);
    out << scene.dump(2) << "\n";
    if (!out.flush()) throw InputError(path, "", "cannot write the scene file");
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw InputError(path, "", "cannot write the scene file");
  }
}

}  // namespace

RenderedImage renderImage(const SceneDesc& desc, const RenderOptions& options,
                          SceneDataCache& cache) {
  const auto t0 = Clock::now();
  bool loaded = false;
  const bool terminal = !options.quiet && ::isatty(STDERR_FILENO);
  if (terminal) std::fprintf(stderr, "\rfieldray: loading %s", desc.field.file.c_str());
  const std::shared_ptr<const SceneData> data = cache.get(desc, &loaded);
  if (terminal) std::fprintf(stderr, "\r\033[K");  // the line is the progress's from here
  if (loaded)
    for (const std::string& w : data->warnings)
      std::fprintf(stderr, "fieldray: warning: %s\n", w.c_str());
  const View view = makeView(*data, desc);
  for (const std::string& w : view.warnings)
    std::fprintf(stderr, "fieldray: warning: %s\n", w.c_str());
  const auto t1 = Clock::now();
  RenderStats stats;
  RenderedImage out;
  {
    ProgressReporter reporter(terminal, t0);
    out = fieldray::renderImage(
        *data, view, [&](double f) { reporter(f); }, &stats);
  }
  const auto t2 = Clock::now();
  const bool emitterLike = view.mode == Mode::Emitter || view.mode == Mode::Xray;
  for (const auto& [name, values] : out.channels)
    if (emitterLike && name == "A" &&
        std::none_of(values.begin(), values.end(), [](float a) { return a > 0; }))
      std::fprintf(stderr,
                   "fieldray: warning: %s: no pixel sees any density (check field.range, the "
                   "camera, clip planes and bounds)\n",
                   desc.file.c_str());
  if (options.stats) {
    const double render = seconds(t2 - t1);
    std::fprintf(stderr, "fieldray: %s %.3f s, render and colour %.3f s",
                 loaded ? "load" : "view (data reused)", seconds(t1 - t0), render);
    if (stats.rays)
      std::fprintf(stderr, " (%.2f Mrays/s, %.1f Msamples/s)", stats.rays / render / 1e6,
                   stats.samples / render / 1e6);
    std::fprintf(stderr, "\n");
  }
  return out;
}

nlohmann::json readSceneWithOverrides(const std::string& file,
                                      const std::vector<std::string>& overrides) {
  nlohmann::json json = readJsonFile(file);
  for (const std::string& assignment : overrides) {
    try {
      applyOverride(json, assignment);
    } catch (const InputError& e) {
      throw InputError(file, e.jsonPath(), e.message());
    }
  }
  return json;
}

/// The scene of a quick look at a field file: the field by its extension, a framing camera,
/// everything else at its defaults. The path is made absolute so that a saved scene renders
/// from anywhere.
nlohmann::json quickLookScene(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file, "", "is a directory, not a scene or field file");
  const std::string absolute = std::filesystem::absolute(file, ec).lexically_normal().string();
  return {{"description", "quick look at " + file + " (fieldray render FILE)"},
          {"field", {{"type", "auto"}, {"file", ec ? file : absolute}}},
          {"camera", {{"view", "auto"}}}};
}

namespace {

/// --size WxH, --view V: shorthands for --set image.* and camera.view.
void applyShorthands(nlohmann::json& json, const RenderOptions& options) {
  if (!options.size.empty()) {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(options.size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 ||
        (x != 'x' && x != 'X'))
      throw InputError("", "--size", "expected WxH, e.g. 800x600, got \"" + options.size + "\"");
    json["image"]["width"] = w;
    json["image"]["height"] = h;
  }
  if (!options.view.empty()) {
    if (!json.contains("camera") || !json["camera"].is_object() || json["camera"].contains("eye"))
      json["camera"] = nlohmann::json::object();  // the view replaces a placed camera
    json["camera"]["view"] = options.view;
  }
}

}  // namespace

int runRender(const RenderOptions& options) {
  const bool quickLook = lowerExtension(options.scene) != ".json" && formatOfFile(options.scene);
  nlohmann::json json =
      quickLook ? quickLookScene(options.scene) : readSceneWithOverrides(options.scene, {});
  applyShorthands(json, options);
  for (const std::string& assignment : options.overrides) {
    try {
      applyOverride(json, assignment);
    } catch (const InputError& e) {
      throw InputError(options.scene, e.jsonPath(), e.message());
    }
  }
  const SceneDesc desc = parseScene(json, options.scene);
  std::vector<std::string> outputs = options.outputs;
  if (outputs.empty() && !desc.output.empty()) outputs.push_back(desc.output);
  if (outputs.empty())
    throw InputError(options.scene, "output", "no output: give -o FILE or \"output\"");
  for (const std::string& out : outputs) checkOutputPath(out);
  if (!options.saveScene.empty()) writeSceneFile(options.saveScene, json);

  if (desc.animation.frames == 0) {
    if (!options.frames.empty())
      throw InputError(options.scene, "animation", "--frames needs an \"animation\" block");
    SceneDataCache cache;
    writeRendered(renderImage(desc, options, cache), outputs);
    if (!options.quiet)
      for (const std::string& out : outputs)
        std::fprintf(stderr, "fieldray: wrote %s\n", out.c_str());
    return 0;
  }
  const FrameRange range = parseFrameRange(options.frames, desc.animation.frames);
  SceneDataCache cache;  // a frame reloads only when a keyframed data-bearing key changes
  for (int k = range.first; k <= range.last; ++k) {
    const SceneDesc frame = frameScene(json, desc, k);
    std::vector<std::string> named;
    for (const std::string& out : outputs)
      named.push_back(frameFileName(out, k, desc.animation.frames));
    writeRendered(renderImage(frame, options, cache), named);
    if (!options.quiet)
      std::fprintf(stderr, "fieldray: frame %d of %d -> %s\n", k, desc.animation.frames,
                   named.front().c_str());
  }
  return 0;
}

}  // namespace fieldray::cli
