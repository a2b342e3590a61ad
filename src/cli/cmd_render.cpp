#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <sstream>

#include "color_output.h"
#include "commands.h"
#include "fieldray/error.h"
#include "fieldray/render.h"
#include "fieldray/scene_parse.h"

namespace fieldray::cli {
namespace {

/// Percent done on stderr, only on a terminal and only once a render takes longer than 0.5 s.
class ProgressReporter {
 public:
  explicit ProgressReporter(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
  ~ProgressReporter() {
    if (shown_) std::fprintf(stderr, "\rfieldray: rendering 100%%\n");
  }
  void operator()(double fraction) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const int percent = int(fraction * 100);
    if (percent == lastPercent_ || std::chrono::steady_clock::now() - start_ < std::chrono::milliseconds(500)) return;
    lastPercent_ = percent;
    shown_ = true;
    std::fprintf(stderr, "\rfieldray: rendering %3d%%", percent);
  }

 private:
  bool enabled_, shown_ = false;
  int lastPercent_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

std::string rangeText(double lo, double hi) {
  std::ostringstream s;
  s.precision(9);
  s << lo << " " << hi;
  return s.str();
}

}  // namespace

int runRender(const RenderOptions& options) {
  nlohmann::json json = readJsonFile(options.scene);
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
  if (outputs.empty()) throw InputError(options.scene, "output", "no output: give -o FILE or \"output\"");
  for (const std::string& out : outputs) checkOutputPath(out);

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto scene = buildScene(desc);
  for (const std::string& w : scene->warnings) std::fprintf(stderr, "fieldray: warning: %s\n", w.c_str());
  const auto t1 = Clock::now();
  PropertyImage properties;
  RenderStats stats;
  {
    ProgressReporter reporter(!options.quiet && ::isatty(STDERR_FILENO));
    properties = renderProperties(*scene, [&](double f) { reporter(f); }, &stats);
  }
  const auto t2 = Clock::now();
  ImageMetadata metadata = {
      {"fieldray:field_range", rangeText(scene->rangeLo, scene->rangeHi)},
      {"fieldray:model", "emitter tau=" + std::to_string(desc.model.tau) + " gamma=" + std::to_string(desc.model.gamma) +
                             " step=" + std::to_string(desc.model.step)},
  };
  writeColored(outputs, properties, desc.color, desc.source, metadata);
  if (options.stats) {
    const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
    const double render = seconds(t2 - t1);
    std::fprintf(stderr,
                 "fieldray: build %.3f s, render %.3f s (%.2f Mrays/s, %.1f Msamples/s), colour and write %.3f s\n",
                 seconds(t1 - t0), render, stats.rays / render / 1e6, stats.samples / render / 1e6,
                 seconds(Clock::now() - t2));
  }
  return 0;
}

}  // namespace fieldray::cli
