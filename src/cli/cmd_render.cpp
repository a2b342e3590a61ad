// `fieldray render`: one scene, or every frame of its animation, in the scene's mode.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>

#include "color_output.h"
#include "commands.h"
#include "fieldray/animation.h"
#include "fieldray/error.h"
#include "fieldray/modes.h"
#include "fieldray/render.h"
#include "fieldray/scene_parse.h"
#include "render_image.h"

namespace fieldray::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// Percent done on stderr, only on a terminal and only once a render takes longer than 0.5 s.
class ProgressReporter {
 public:
  explicit ProgressReporter(bool enabled) : enabled_(enabled), start_(Clock::now()) {}
  ~ProgressReporter() {
    if (shown_) std::fprintf(stderr, "\rfieldray: rendering 100%%\n");
  }
  void operator()(double fraction) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const int percent = int(fraction * 100);
    if (percent == lastPercent_ || Clock::now() - start_ < std::chrono::milliseconds(500)) return;
    lastPercent_ = percent;
    shown_ = true;
    std::fprintf(stderr, "\rfieldray: rendering %3d%%", percent);
  }

 private:
  bool enabled_, shown_ = false;
  int lastPercent_ = -1;
  Clock::time_point start_;
  std::mutex mutex_;
};

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

RenderedImage renderImage(const SceneDesc& desc, const RenderOptions& options) {
  const auto t0 = Clock::now();
  const auto scene = buildScene(desc);
  for (const std::string& w : scene->warnings)
    std::fprintf(stderr, "fieldray: warning: %s\n", w.c_str());
  const auto t1 = Clock::now();
  RenderedImage out;
  out.width = desc.image.width;
  out.height = desc.image.height;
  out.metadata = {
      {"fieldray:field_range", rangeText(scene->rangeLo, scene->rangeHi)},
      {"fieldray:model", "tau=" + std::to_string(desc.model.tau) +
                             " gamma=" + std::to_string(desc.model.gamma) +
                             " step=" + std::to_string(desc.model.step)},
  };
  RenderStats stats;
  auto emitter = [&] {
    ProgressReporter reporter(!options.quiet && ::isatty(STDERR_FILENO));
    return renderProperties(
        *scene, [&](double f) { reporter(f); }, &stats);
  };
  if (desc.mode == Mode::Emitter || desc.mode == Mode::Xray) {
    const PropertyImage properties = emitter();
    ColorRanges ranges;
    out.rgb = colorize(desc, properties, ranges);
    addColorMetadata(out.metadata, desc, ranges);
    for (const NamedChannel& c : propertyChannels(properties))
      out.channels.emplace_back(c.name, *c.values);
  } else if (desc.mode == Mode::Threshold) {
    ThresholdImage img = renderThreshold(*scene);
    out.rgb = std::move(img.rgb);
    out.metadata.emplace_back("fieldray:scene", desc.source.dump());
    out.channels = {{"Z", std::move(img.Z)},
                    {"A", std::move(img.A)},
                    {"N.x", std::move(img.Nx)},
                    {"N.y", std::move(img.Ny)},
                    {"N.z", std::move(img.Nz)}};
  } else {
    SliceImage img = renderSlices(*scene);
    if (desc.slices.emitter) {
      // The planes over the emitter of the half-space behind them.
      const PropertyImage properties = emitter();
      ColorRanges ranges;
      const std::vector<float> behind = colorize(desc, properties, ranges);
      const double a = desc.slices.opacity;
      for (std::size_t i = 0; i < properties.pixelCount(); ++i)
        for (int c = 0; c < 3; ++c)
          img.rgb[3 * i + c] = img.A[i] > 0
                                   ? float(a * img.rgb[3 * i + c] + (1 - a) * behind[3 * i + c])
                                   : behind[3 * i + c];
    }
    out.rgb = std::move(img.rgb);
    out.metadata.emplace_back("fieldray:scene", desc.source.dump());
    out.channels = {{"V", std::move(img.V)}, {"Z", std::move(img.Z)}, {"A", std::move(img.A)}};
  }
  const auto t2 = Clock::now();
  if (options.stats) {
    const double render = seconds(t2 - t1);
    std::fprintf(stderr, "fieldray: build %.3f s, render and colour %.3f s", seconds(t1 - t0),
                 render);
    if (stats.rays)
      std::fprintf(stderr, " (%.2f Mrays/s, %.1f Msamples/s)", stats.rays / render / 1e6,
                   stats.samples / render / 1e6);
    std::fprintf(stderr, "\n");
  }
  return out;
}

void writeRendered(const RenderedImage& image, const std::vector<std::string>& outputs) {
  std::vector<NamedChannel> channels;
  for (const auto& [name, values] : image.channels) channels.push_back({name, &values});
  for (const std::string& out : outputs)
    writeImage(out, image.width, image.height, image.rgb, channels, image.metadata);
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

int runRender(const RenderOptions& options) {
  const nlohmann::json json = readSceneWithOverrides(options.scene, options.overrides);
  const SceneDesc desc = parseScene(json, options.scene);
  std::vector<std::string> outputs = options.outputs;
  if (outputs.empty() && !desc.output.empty()) outputs.push_back(desc.output);
  if (outputs.empty())
    throw InputError(options.scene, "output", "no output: give -o FILE or \"output\"");
  for (const std::string& out : outputs) checkOutputPath(out);

  if (desc.animation.frames == 0) {
    if (!options.frames.empty())
      throw InputError(options.scene, "animation", "--frames needs an \"animation\" block");
    writeRendered(renderImage(desc, options), outputs);
    return 0;
  }
  const FrameRange range = parseFrameRange(options.frames, desc.animation.frames);
  for (int k = range.first; k <= range.last; ++k) {
    const SceneDesc frame = frameScene(json, desc, k);
    std::vector<std::string> named;
    for (const std::string& out : outputs)
      named.push_back(frameFileName(out, k, desc.animation.frames));
    writeRendered(renderImage(frame, options), named);
    if (!options.quiet && ::isatty(STDERR_FILENO))
      std::fprintf(stderr, "fieldray: frame %d of %d -> %s\n", k, desc.animation.frames,
                   named.front().c_str());
  }
  return 0;
}

}  // namespace fieldray::cli
