// Cross-sections (the paper's Figure 7) as a tile integrator: planes texture-mapped with the
// field where they lie in S, alone or over the emitter of the half-space behind them.
#include <cmath>
#include <limits>
#include <optional>

#include "fieldray/color/color_map.h"
#include "tile_loop.h"

namespace fieldray {
namespace {

const char* const kSliceChannels[] = {"slice.V", "slice.Z", "slice.A"};
const char* const kSliceOutputs[] = {"V", "Z", "A"};

/// The raw values the planes' colours run between.
ValueRange sliceRange(const View& view) {
  return view.slices.range ? *view.slices.range
                           : ValueRange{view.normalization.lo, view.normalization.hi()};
}

/// A plane point's colour at x̂ ∈ [0, 1] of the slice range, dimmed by `shade`: the colour
/// map when one is named, else the hue ramp (slices.hue) or grey.
void sliceColor(const View& view, double x01, double shade, float rgb[3]) {
  if (view.color.map != NamedMap::Hsv) {
    mapToRgb(view.color.map, x01, 1, shade, rgb);  // color.map colours the planes too
  } else if (view.slices.hue) {
    hsvToRgb(240 * (1 - x01), 1, shade, rgb);
  } else {
    for (int c = 0; c < 3; ++c) rgb[c] = float(x01 * shade);
  }
}

void developSlices(const RenderContext& context, Film& film, RenderedImage& image) {
  const View& view = context.view;
  image.rgb = std::move(film.rgb);
  image.metadata.emplace_back("fieldray:scene", view.sceneJson);
  if (view.color.legend) {
    // The planes' scale in the field's raw values (the emitter behind them has its own).
    const ValueRange r = sliceRange(view);
    LegendScale scale = linearLegendScale(r.lo, r.hi, legendTickCount(view.image.width),
                                          "field value on the planes (data units)");
    drawLegendStrip(image.rgb, view.image.width, view.image.height, view.color.background, scale,
                    [&](double x, float rgb[3]) { sliceColor(view, x, 1, rgb); });
    addLegendTicks(image.metadata, scale);
  }
  for (int c = 0; c < 3; ++c)
    image.channels.emplace_back(kSliceOutputs[c], film.take(kSliceChannels[c]));
}

/// The planes: slice.V, slice.Z, slice.A and their colour, written as V, Z, A.
class SliceIntegrator final : public TileIntegrator {
 public:
  /// With a slab: only the plane points inside it are sampled (docs/design.md §12).
  explicit SliceIntegrator(std::optional<OwnedSlab> slab = std::nullopt) : slab_(slab) {}
  void addChannels(const RenderContext& context, Film& film) const override;
  unsigned long long renderTile(const RenderContext& context, const PixelTile& tile,
                                Film& film) const override;
  void develop(const RenderContext& context, Film& film, RenderedImage& image) const override {
    developSlices(context, film, image);
  }

 private:
  std::optional<OwnedSlab> slab_;
};

/// The planes over the emitter of the half-space behind them (the view's clip planes cut S).
class SliceOverEmitterIntegrator final : public TileIntegrator {
 public:
  void addChannels(const RenderContext& context, Film& film) const override {
    emitter_.addChannels(context, film);
    slices_.addChannels(context, film);
  }
  unsigned long long renderTile(const RenderContext& context, const PixelTile& tile,
                                Film& film) const override {
    return emitter_.renderTile(context, tile, film) + slices_.renderTile(context, tile, film);
  }
  void develop(const RenderContext& context, Film& film, RenderedImage& image) const override;

 private:
  EmitterIntegrator emitter_;
  SliceIntegrator slices_;
};

void SliceIntegrator::addChannels(const RenderContext&, Film& film) const {
  film.rgb.assign(3 * film.pixelCount(), 0);
  for (const char* name : kSliceChannels) film.add(name);
}

unsigned long long SliceIntegrator::renderTile(const RenderContext& context, const PixelTile& tile,
                                               Film& film) const {
  const View& view = context.view;
  const ValueRange range = sliceRange(view);  // (not a structured binding: the lambda reads it)
  const double lo = range.lo, hi = range.hi;
  const double invSpan = hi > lo ? 1 / (hi - lo) : 0;
  float* out[3];
  for (int c = 0; c < 3; ++c) out[c] = film[kSliceChannels[c]].data();
  return visitField(context.data, [&](const auto& field) {
    BoundaryScratch scratch;
    std::vector<RayInterval> intervals;
    unsigned long long samples = 0;
    forEachPixel(context, tile, [&](std::size_t i, const WorldRay& ray) {
      context.data.boundary->intervals(ray, view.clips, scratch, intervals);
      // The nearest plane point that lies in S (extent ∩ bounds, clip planes applied).
      double best = std::numeric_limits<double>::infinity();
      const FittedPlane* bestPlane = nullptr;
      for (const FittedPlane& p : view.slicePlanes) {
        const double nd = p.normal.dot(ray.dir());
        if (nd == 0) continue;
        const double t = p.normal.dot(p.point - ray.eye()) / nd;
        if (!(t >= 0 && t < best)) continue;
        const double eps = 1e-9 * (1 + t);
        for (const RayInterval& iv : intervals)
          if (t >= iv.t0 - eps && t <= iv.t1 + eps) {
            best = t;
            bestPlane = &p;
            break;
          }
      }
      float* rgb = &film.rgb[3 * i];
      // Another slab holds the point (and the data there): it draws the pixel.
      if (bestPlane && slab_) {
        const double s = slab_->normal.dot(ray(best));
        if (!(s >= slab_->lo && s < slab_->hi)) bestPlane = nullptr;
      }
      if (!bestPlane) {
        for (int c = 0; c < 3; ++c) rgb[c] = float(view.color.background[c]);
        return;
      }
      double v = field.raySampler(ray).value(best);
      if (std::isnan(v)) v = view.normalization.lo;  // outside every cell of a mesh (a crack)
      ++samples;
      const double shade =
          0.65 + 0.35 * std::abs(bestPlane->normal.dot(ray.dir()));  // orientation cue
      sliceColor(view, normalizeDensity(v, lo, invSpan), shade, rgb);
      out[0][i] = float(v);
      out[1][i] = float(best);
      out[2][i] = 1;
    });
    return samples;
  });
}

void SliceOverEmitterIntegrator::develop(const RenderContext& context, Film& film,
                                         RenderedImage& image) const {
  // The planes, with their opacity, over the emitter's colour of the half-space behind them.
  PropertyImage properties;
  ColorRanges ranges;
  const std::vector<float> behind = emitter_.colour(context, film, properties, ranges);
  const std::vector<float>& hit = film[kSliceChannels[2]];
  const double a = context.view.slices.opacity;
  for (std::size_t i = 0; i < film.pixelCount(); ++i)
    for (int c = 0; c < 3; ++c)
      film.rgb[3 * i + c] = hit[i] > 0
                                ? float(a * film.rgb[3 * i + c] + (1 - a) * behind[3 * i + c])
                                : behind[3 * i + c];
  developSlices(context, film, image);
}

}  // namespace

std::unique_ptr<TileIntegrator> makeSliceIntegrator(bool overEmitter, const OwnedSlab* slab) {
  if (overEmitter) return std::make_unique<SliceOverEmitterIntegrator>();
  return std::make_unique<SliceIntegrator>(slab ? std::optional<OwnedSlab>(*slab) : std::nullopt);
}

}  // namespace fieldray
