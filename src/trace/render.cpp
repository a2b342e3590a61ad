#include "fieldray/trace/render.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <atomic>
#include <stdexcept>

#include "fieldray/color/colorize.h"
#include "fieldray/util/error.h"
#include "fieldray/util/float_environment.h"
#include "tile_loop.h"

namespace fieldray {

void forEachTile(const RenderContext& context, const std::function<void(const PixelTile&)>& fn) {
  // The workers take the floating-point settings the context captures here.
  const DefaultFloatEnvironment environment;  // nests: a no-op under renderImage's
  tbb::task_group_context tbbContext(
      tbb::task_group_context::isolated,
      tbb::task_group_context::default_traits | tbb::task_group_context::fp_settings);
  tbb::parallel_for(
      tbb::blocked_range2d<int>(0, context.view.image.height, 16, 0, context.view.image.width, 16),
      [&](const tbb::blocked_range2d<int>& r) {
        fn(PixelTile{r.cols().begin(), r.cols().end(), r.rows().begin(), r.rows().end()});
      },
      tbb::auto_partitioner(), tbbContext);
}

namespace {

/// The one tile loop: every tile of the context's image through the integrator. `progress`
/// hears of every finished tile and, so that it can stop a render within a ray, after every
/// ray too (a ProgressFn is cheap to call: each one throttles itself).
Film traceTiles(RenderContext context, const TileIntegrator& integrator,
                const ProgressFn& progress, RenderStats* stats) {
  const int width = context.view.image.width, height = context.view.image.height;
  Film film(width, height);
  integrator.addChannels(context, film);
  std::atomic<std::size_t> done{0};
  std::atomic<unsigned long long> samples{0};
  const double total = double(width) * height;
  if (progress) context.afterRay = [&] { progress(done.load(std::memory_order_relaxed) / total); };
  // 16×16 tiles; pixels are independent, so any schedule gives the same film.
  forEachTile(context, [&](const PixelTile& tile) {
    samples += integrator.renderTile(context, tile, film);
    const std::size_t n = done += std::size_t(tile.x1 - tile.x0) * (tile.y1 - tile.y0);
    if (progress) progress(n / total);
  });
  if (stats) *stats = {std::size_t(width) * height, samples.load()};
  return film;
}

}  // namespace

const std::vector<float>& RenderedImage::channel(const std::string& name) const {
  for (const auto& [n, values] : channels)
    if (n == name) return values;
  throw std::out_of_range("no channel \"" + name + "\" in this image");
}

void writeRendered(const RenderedImage& image, const std::vector<std::string>& paths) {
  // An image a caller of the library built or edited is checked as a render makes it: its
  // colour whole rows of the width (a legend adds rows below), at least the height's, and every
  // channel one value per pixel (a short one was read past its end).
  const std::string where = paths.empty() ? std::string() : paths.front();
  if (image.width < 1 || image.height < 1 || image.width > 16384 || image.height > 16384)
    throw InputError(where, "",
                     "the image to write is " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + " pixels");
  const std::size_t pixels = std::size_t(image.width) * std::size_t(image.height);
  if (image.rgb.size() % (3 * std::size_t(image.width)) != 0 || image.rgb.size() < 3 * pixels)
    throw InputError(where, "",
                     "the image's colour holds " + std::to_string(image.rgb.size()) +
                         " values, not whole RGB rows of " + std::to_string(image.width) +
                         " pixels");
  for (const auto& [name, values] : image.channels)
    if (values.size() != pixels)
      throw InputError(where, "",
                       "channel " + name + " holds " + std::to_string(values.size()) +
                           " values, not one per pixel (" + std::to_string(pixels) + ")");
  std::vector<NamedChannel> channels;
  for (const auto& [name, values] : image.channels) channels.push_back({name, &values});
  writeImages(paths, image.width, image.height, image.rgb, channels, image.metadata);
}

Film renderFilm(const SceneData& data, const View& view, const TileIntegrator& integrator,
                const ProgressFn& progress, RenderStats* stats) {
  const RenderContext context{data, view, Camera(view.camera, view.image.width, view.image.height)};
  return traceTiles(context, integrator, progress, stats);
}

RenderedImage renderImage(const SceneData& data, const View& view, const ProgressFn& progress,
                          RenderStats* stats) {
  const DefaultFloatEnvironment environment;  // the colour phase too
  const auto integrator = makeTileIntegrator(view);
  const RenderContext context{data, view, Camera(view.camera, view.image.width, view.image.height)};
  Film film = traceTiles(context, *integrator, progress, stats);
  return developFilm(context, *integrator, film);
}

RenderedImage developFilm(const RenderContext& context, const TileIntegrator& integrator,
                          Film& film) {
  const DefaultFloatEnvironment environment;
  const SceneData& data = context.data;
  const View& view = context.view;
  RenderedImage image;
  image.width = view.image.width;
  image.height = view.image.height;
  image.metadata = {
      {"fieldray:field_range", rangeText(view.normalization.lo, view.normalization.hi())},
      {"fieldray:model", "tau=" + std::to_string(view.model.tau) +
                             " gamma=" + std::to_string(view.model.gamma) +
                             " step=" + std::to_string(view.model.step)},
      {"fieldray:world_per_fitted", numberText(1 / data.fitScale)},
      {"fieldray:frame", worldFrameName(data.info.frame)},
  };
  // What the picture shows (docs/design.md §3): the field's own name and units.
  if (!data.info.name.empty()) image.metadata.emplace_back("fieldray:field_name", data.info.name);
  if (!data.info.units.empty())
    image.metadata.emplace_back("fieldray:field_units", data.info.units);
  integrator.develop(context, film, image);
  return image;
}

RenderedImage renderNearestHitSlab(const SceneData& data, const View& view, const OwnedSlab& slab) {
  const DefaultFloatEnvironment environment;
  if (!(view.mode == Mode::Threshold || (view.mode == Mode::Slice && !view.slices.emitter)))
    throw InputError("", "mode", "not a surface mode (threshold, or slices without the emitter)");
  const auto integrator = view.mode == Mode::Threshold ? makeThresholdIntegrator(&slab)
                                                       : makeSliceIntegrator(false, &slab);
  const RenderContext context{data, view, Camera(view.camera, view.image.width, view.image.height)};
  Film film = traceTiles(context, *integrator, {}, nullptr);
  return developFilm(context, *integrator, film);
}

std::unique_ptr<TileIntegrator> makeTileIntegrator(const View& view) {
  switch (view.mode) {
    case Mode::Emitter:
    case Mode::Xray:  // the x-ray model is a colour mapping of the emitter's Λ, A
      break;
    case Mode::Threshold:
      return makeThresholdIntegrator();
    case Mode::Slice:
      return makeSliceIntegrator(view.slices.emitter);
  }
  return std::make_unique<EmitterIntegrator>();
}

std::unique_ptr<TileIntegrator> makeEmitterIntegrator() {
  return std::make_unique<EmitterIntegrator>();
}

Film renderFilm(const Scene& scene) {
  return renderFilm(*scene.data, scene.view, *makeTileIntegrator(scene.view));
}

PropertyImage renderProperties(const Scene& scene, const ProgressFn& progress, RenderStats* stats) {
  const EmitterIntegrator emitter;
  Film film = renderFilm(*scene.data, scene.view, emitter, progress, stats);
  return propertiesFromFilm(film);
}

LegendUnits legendUnitsOf(const View& view, double worldPerFitted) {
  LegendUnits units;
  units.fieldLo = view.normalization.lo;
  units.fieldHi = view.normalization.hi();
  units.transfer = view.normalization.isTransfer();
  units.worldPerFitted = worldPerFitted;
  return units;
}

LegendUnits legendUnitsOf(const SceneData& data, const View& view) {
  LegendUnits units = legendUnitsOf(view, 1 / data.fitScale);
  units.fieldName = data.info.name;
  units.fieldUnits = data.info.units;
  return units;
}

const std::vector<float>* findChannel(const RenderedImage& image, const std::string& name) {
  for (const auto& [channel, values] : image.channels)
    if (channel == name) return &values;
  return nullptr;
}

PropertyImage propertiesOfImage(const RenderedImage& image, const std::string& file) {
  PropertyImage p(image.width, image.height);
  const auto property = p.properties();
  for (std::size_t c = 0; c < kPropertyCount; ++c) {
    const std::vector<float>* values = findChannel(image, kPropertyChannels[c]);
    if (!values)
      throw InputError(file, "mode",
                       "only emitter and xray images re-map without re-tracing (threshold and "
                       "slice images are shaded as they are traced)");
    *property[c] = *values;
  }
  if (findChannel(image, kSurfaceChannels[0])) {
    const auto surfaces = p.surfaces();
    for (std::size_t c = 0; c < surfaces.size(); ++c)
      *surfaces[c] = *findChannel(image, kSurfaceChannels[c]);
  }
  for (const auto& [name, values] : image.channels) {  // attributes: name.peak with name.mean
    const std::string attribute = attributeOfPeakChannel(name);
    if (attribute.empty()) continue;
    if (const std::vector<float>* mean = findChannel(image, attributeChannel(attribute, true)))
      p.attributes.push_back({attribute, values, *mean});
  }
  return p;
}

}  // namespace fieldray
