// `fieldray render`: one scene, or every frame of its animation, in the scene's mode.
#include <unistd.h>

#include <algorithm>
#include <atomic>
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
#include "fieldray/session/animation_look.h"
#include "fieldray/session/session.h"
#include "fieldray/util/error.h"
#include "override_errors.h"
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
      : enabled_(enabled),
        loadStart_(loadStart),
        start_(Clock::now()),
        nextLine_((start_ + std::chrono::milliseconds(500)).time_since_epoch().count()) {}
  ~ProgressReporter() {
    if (shown_)
      std::fprintf(stderr, "\rfieldray: rendering 100%%, %.1f s%30s\n",
                   seconds(Clock::now() - loadStart_), "");
  }
  /// Called after every ray on every thread: a clock read and a relaxed load unless the line
  /// is due (every 100 ms from 0.5 s on).
  void operator()(double fraction) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (now.time_since_epoch().count() < nextLine_.load(std::memory_order_relaxed)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    nextLine_ = (now + std::chrono::milliseconds(100)).time_since_epoch().count();
    const int percent = int(fraction * 100);
    if (percent == lastPercent_) return;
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
  std::atomic<Clock::rep> nextLine_;  ///< no line before this (clock ticks)
  std::mutex mutex_;
};

/// The scene as rendered, pretty-printed; written beside the target and renamed, so a failed
/// write leaves no partial file.
/// --save-scene's file: a .json that is not the scene being rendered (it was overwritten
/// without a word), and, where it exists, a regular file (through a link, as -o writes).
void checkSceneFilePath(const std::string& path, const std::string& input) {
  if (path.empty()) throw InputError("", "--save-scene", "needs a file name (S.json)");
  if (lowerExtension(path) != ".json")
    throw InputError(path, "", "--save-scene writes a .json file");
  std::error_code ec;
  if (std::filesystem::equivalent(path, input, ec))
    throw InputError(path, "--save-scene",
                     "would overwrite the scene being rendered; save to another file");
  (void)outputTarget(path);  // refuses a folder, a FIFO or a device where the file would go
}

void writeSceneFile(const std::string& path, const nlohmann::json& scene) {
  // Written through a symbolic link, like an image: the link stays, its target gets the file.
  const std::filesystem::path target(outputTarget(path)), temp = target.string() + ".tmp";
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

Rendering renderReporting(Session& session, const SceneDesc& desc, const RenderOptions& options) {
  const auto t0 = Clock::now();
  const bool terminal = !options.quiet && ::isatty(STDERR_FILENO);
  if (terminal) std::fprintf(stderr, "\rfieldray: loading %s", desc.field.file.c_str());
  std::vector<std::string> loadWarnings;
  bool loaded = false;
  session.data(desc, &loadWarnings, &loaded);
  if (terminal) std::fprintf(stderr, "\r\033[K");  // the line is the progress's from here
  for (const std::string& w : loadWarnings)
    std::fprintf(stderr, "fieldray: warning: %s\n", w.c_str());
  const auto t1 = Clock::now();
  Rendering rendering;
  {
    ProgressReporter reporter(terminal, t0);
    rendering = session.render(desc, [&](double f) { reporter(f); });
  }
  for (const std::string& w : rendering.warnings)
    std::fprintf(stderr, "fieldray: warning: %s\n", w.c_str());
  if (options.stats) {
    const double render = rendering.renderSeconds;
    std::fprintf(stderr, "fieldray: %s %.3f s, render and colour %.3f s",
                 loaded ? "load" : "view (data reused)", seconds(t1 - t0) + rendering.loadSeconds,
                 render);
    if (rendering.stats.rays)
      std::fprintf(stderr, " (%.2f Mrays/s, %.1f Msamples/s)", rendering.stats.rays / render / 1e6,
                   rendering.stats.samples / render / 1e6);
    std::fprintf(stderr, "\n");
  }
  return rendering;
}

namespace {

int renderScene(const RenderOptions& options) {
  const std::unique_ptr<Session> session = Session::open(options.scene);
  const nlohmann::json json =
      session->withOverrides({}, options.overrides, options.shorthands);
  const SceneDesc desc = parseScene(json, options.scene);
  std::vector<std::string> outputs = options.outputs;
  if (outputs.empty() && !desc.output.empty()) outputs.push_back(desc.output);
  if (outputs.empty())
    throw InputError(options.scene, "output", "no output: give -o FILE or \"output\"");
  for (const std::string& out : outputs) checkOutputPath(out);
  if (options.saveSceneGiven) checkSceneFilePath(options.saveScene, options.scene);

  if (desc.animation.frames == 0) {
    if (!options.frames.empty())
      throw InputError(options.scene, "animation", "--frames needs an \"animation\" block");
    Rendering rendering = renderReporting(*session, desc, options);
    // The scene as rendered, every default spelled out, for the user to edit.
    if (options.saveSceneGiven) writeSceneFile(options.saveScene, effectiveScene(json, rendering));
    writeRendered(rendering.image, outputs);
    if (!options.quiet)
      for (const std::string& out : outputs)
        std::fprintf(stderr, "fieldray: wrote %s\n", out.c_str());
    return 0;
  }
  const FrameRange range = parseFrameRange(options.frames, desc.animation.frames);
  // The framing and the colour ranges hold still over the whole animation.
  const AnimationLook look = resolveAnimationLook(*session, json, desc);
  if (options.saveSceneGiven) {
    // An animation's camera moves; its fixed colour block is what the frames share.
    nlohmann::json saved = json;
    if (look.color) saved["color"] = colorToJson(*look.color);
    writeSceneFile(options.saveScene, saved);
  }
  if (options.stats && look.sampledFrames)
    std::fprintf(stderr, "fieldray: animation look: %d frames rendered small, %d loads, %.3f s\n",
                 look.sampledFrames, look.loads, look.seconds);
  // A frame reloads only when a keyframed data-bearing key changes (the session's cache).
  for (int k = range.first; k <= range.last; ++k) {
    const SceneDesc frame = applyAnimationLook(look, frameScene(json, desc, k));
    std::vector<std::string> named;
    for (const std::string& out : outputs)
      named.push_back(frameFileName(out, k, desc.animation.frames));
    writeRendered(renderReporting(*session, frame, options).image, named);
    if (!options.quiet)
      std::fprintf(stderr, "fieldray: frame %d of %d -> %s\n", k, desc.animation.frames,
                   named.front().c_str());
  }
  return 0;
}

}  // namespace

int runRender(const RenderOptions& options) {
  return noteOverrides(options.overrides, [&] { return renderScene(options); });
}

}  // namespace fieldray::cli
