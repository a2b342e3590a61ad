// Private: the pixel loop inside one tile, shared by every integrator, and the concrete
// integrators' makers (the emitter's class too: combined modes hold it).
#pragma once

#include <cstddef>
#include <functional>

#include "fieldray/color/colorize.h"
#include "fieldray/trace/render.h"
#include "fieldray/trace/tile_integrator.h"

namespace fieldray {

/// Calls fn(i, ray) for every pixel of the tile (i = y·width + x), rows top to bottom.
template <class PixelFn>
void forEachPixel(const RenderContext& context, const PixelTile& tile, PixelFn&& fn) {
  const std::size_t width = std::size_t(context.view.image.width);
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      fn(std::size_t(y) * width + x, context.camera.pixelRay(x, y));
      if (context.afterRay) context.afterRay();
    }
}

/// Calls fn(tile) for every 16×16 tile of the image on TBB's threads, under the default
/// floating-point environment (render.cpp).
void forEachTile(const RenderContext& context, const std::function<void(const PixelTile&)>& fn);

/// The image of a traced film: metadata, then the integrator's development (render.cpp).
RenderedImage developFilm(const RenderContext& context, const TileIntegrator& integrator,
                          Film& film);

/// Calls fn(field) with the concrete field type: the once-per-tile dispatch.
template <class Fn>
decltype(auto) visitField(const SceneData& data, Fn&& fn) {
  return std::visit(std::forward<Fn>(fn), data.field);
}

/// The varying density emitter (docs/design.md §1): M, D, I, C, A, and the drawn surfaces'
/// composite channels; develops into the HSV (or x-ray) colour mapping.
class EmitterIntegrator final : public TileIntegrator {
 public:
  void addChannels(const RenderContext& context, Film& film) const override;
  unsigned long long renderTile(const RenderContext& context, const PixelTile& tile,
                                Film& film) const override;
  void develop(const RenderContext& context, Film& film, RenderedImage& image) const override;
  /// The properties moved out of the film and their colour mapping (for combined modes).
  std::vector<float> colour(const RenderContext& context, Film& film, PropertyImage& properties,
                            ColorRanges& ranges, ColorDesc* used = nullptr) const;
};

/// Threshold surfaces (Figure 8): Z, A (hit), N.x, N.y, N.z and the shaded colour.
/// With a slab: only crossings in the segments it owns.
std::unique_ptr<TileIntegrator> makeThresholdIntegrator(const OwnedSlab* slab = nullptr);
/// Cross-section planes (Figure 7), alone or over the emitter of the half-space behind them.
/// Alone with a slab: only the plane points inside it.
std::unique_ptr<TileIntegrator> makeSliceIntegrator(bool overEmitter,
                                                    const OwnedSlab* slab = nullptr);

}  // namespace fieldray
