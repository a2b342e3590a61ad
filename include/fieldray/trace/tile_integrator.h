// Modes as integrators over the one tile loop of render.h (pbrt-v4's ImageTileIntegrator,
// Mitsuba's integrators/). An integrator names the channels it writes, fills them for one
// tile of pixels (dispatching once per tile on the field type, so the per-sample code is
// specialised for it), and at the end develops the film into colour and output channels.
// To add a mode: a TileIntegrator subclass in its own file, and a case in makeTileIntegrator.
#pragma once

#include <memory>

#include "fieldray/trace/camera.h"
#include "fieldray/trace/film.h"
#include "fieldray/trace/render_inputs.h"

namespace fieldray {

struct RenderedImage;

/// What every tile of one render shares.
struct RenderContext {
  const SceneData& data;
  const View& view;
  Camera camera;
  /// Called after each ray (forEachPixel): the render's progress, which may throw to stop it.
  /// Per ray, not per tile, because one tile at a fine step can take half a minute and a
  /// Ctrl-C or a superseded request must stop within a second.
  std::function<void()> afterRay = {};
};

/// A rectangle of pixels [x0, x1) × [y0, y1).
struct PixelTile {
  int x0, x1, y0, y1;
};

class TileIntegrator {
 public:
  virtual ~TileIntegrator() = default;
  /// Adds the channels this integrator writes.
  virtual void addChannels(const RenderContext& context, Film& film) const = 0;
  /// Fills the tile's pixels of those channels; returns the samples taken.
  virtual unsigned long long renderTile(const RenderContext& context, const PixelTile& tile,
                                        Film& film) const = 0;
  /// Turns the finished film into the image's colour, output channels and metadata.
  virtual void develop(const RenderContext& context, Film& film, RenderedImage& image) const = 0;
};

/// The integrator of the view's mode: emitter (and x-ray), threshold, slice, or slices over
/// the emitter.
std::unique_ptr<TileIntegrator> makeTileIntegrator(const View& view);

/// The emitter alone, whatever the view's mode.
std::unique_ptr<TileIntegrator> makeEmitterIntegrator();

}  // namespace fieldray
