// Threshold surfaces (the paper's Figure 8) as a tile integrator: the surface where the field
// crosses a value (or a window's bound), found exactly per segment by bisection on the
// interpolated field, shaded from its gradient.
#include <cmath>
#include <optional>

#include "fieldray/color/color_map.h"
#include "fieldray/field/owned_segments.h"
#include "fieldray/field/ray_march.h"
#include "tile_loop.h"

namespace fieldray {
namespace {

/// A marchSpan sink that stops at the first crossing of the threshold (or a window bound)
/// and places it by bisection on the interpolated field between the two samples.
template <class Sampler>
class ThresholdSearch {
 public:
  ThresholdSearch(const Sampler& sampler, const ThresholdDesc& desc)
      : sampler_(sampler), desc_(desc) {}

  bool inRun() const { return open_; }
  double lastT() const { return t_; }
  bool done() const { return found_; }
  void begin(double t, double v, double) {
    open_ = true;
    t_ = t;
    v_ = v;
  }
  void extend(double t, double v, double) {
    double bound;
    if (!found_ && crossing(v_, v, bound)) {
      hit_ = refine(t_, t, bound);
      found_ = true;
    }
    t_ = t;
    v_ = v;
  }
  void endRun() { open_ = false; }
  bool found() const { return found_; }
  double hit() const { return hit_; }

 private:
  bool inside(double v) const {
    return desc_.window ? v >= desc_.lo && v <= desc_.hi : v >= desc_.value;
  }
  bool crossing(double a, double b, double& bound) const {
    if (inside(a) == inside(b)) return false;
    if (!desc_.window) {
      bound = desc_.value;
    } else {
      const double outer = inside(a) ? b : a;  // the end outside the window names the bound
      bound = outer < desc_.lo ? desc_.lo : desc_.hi;
    }
    return true;
  }
  double refine(double ta, double tb, double bound) const {
    const bool aAbove = sampler_.value(ta) >= bound;
    for (int i = 0; i < 60 && tb - ta > 1e-13 * (1 + std::abs(tb)); ++i) {
      const double tm = 0.5 * (ta + tb);
      if ((sampler_.value(tm) >= bound) == aAbove)
        ta = tm;
      else
        tb = tm;
    }
    return 0.5 * (ta + tb);
  }

  const Sampler& sampler_;
  const ThresholdDesc& desc_;
  bool open_ = false, found_ = false;
  double t_ = 0, v_ = 0, hit_ = 0;
};

/// The surface's colour at ρ (colour by value), or its constant colour.
void surfaceBaseColor(const ThresholdDesc& desc, double rho, float base[3]) {
  for (int c = 0; c < 3; ++c) base[c] = float(desc.color[c]);
  if (desc.colorByValue) hsvToRgb(240 * (1 - rho), 0.75, 1, base);
}

/// The legend strip: the hue scale of a surface coloured by value, in data units (ρ under a
/// transfer function); otherwise the threshold itself as the caption.
void drawThresholdLegend(const View& view, RenderedImage& image) {
  const ThresholdDesc& desc = view.threshold;
  const int width = view.image.width, height = view.image.height;
  const std::string where = desc.window
                                ? "surfaces bounding the window [" + numberText(desc.lo) + ", " +
                                      numberText(desc.hi) + "]"
                                : "surface where the field crosses " + numberText(desc.value);
  const Normalization& n = view.normalization;
  const bool transfer = n.isTransfer();
  LegendScale scale;  // one colour: the caption alone, no ticks
  scale.caption = where;
  LegendBarFn bar;
  if (desc.colorByValue) {
    scale = linearLegendScale(
        transfer ? 0 : n.lo, transfer ? 1 : n.hi(), legendTickCount(width),
        where + (transfer ? ", hue: density (transfer function)" : ", hue: value (data units)"));
    bar = [&](double x, float rgb[3]) {
      surfaceBaseColor(desc, transfer ? x : n.density(n.lo + x * (n.hi() - n.lo)), rgb);
    };
  }
  drawLegendStrip(image.rgb, width, height, view.color.background, scale, bar);
  addLegendTicks(image.metadata, scale);
}

const char* const kThresholdChannels[] = {"Z", "A", "N.x", "N.y", "N.z"};

class ThresholdIntegrator final : public TileIntegrator {
 public:
  /// With a slab: only crossings in the segments it owns (docs/design.md §12).
  explicit ThresholdIntegrator(std::optional<OwnedSlab> slab) : slab_(slab) {}
  void addChannels(const RenderContext&, Film& film) const override {
    film.rgb.assign(3 * film.pixelCount(), 0);
    for (const char* name : kThresholdChannels) film.add(name);
  }
  unsigned long long renderTile(const RenderContext& context, const PixelTile& tile,
                                Film& film) const override;
  void develop(const RenderContext& context, Film& film, RenderedImage& image) const override {
    image.rgb = std::move(film.rgb);
    image.metadata.emplace_back("fieldray:scene", context.view.sceneJson);
    if (context.view.color.legend) drawThresholdLegend(context.view, image);
    for (const char* name : kThresholdChannels) image.channels.emplace_back(name, film.take(name));
  }

 private:
  std::optional<OwnedSlab> slab_;
};

unsigned long long ThresholdIntegrator::renderTile(const RenderContext& context,
                                                   const PixelTile& tile, Film& film) const {
  const View& view = context.view;
  const ThresholdDesc& desc = view.threshold;
  float* out[5];
  for (int c = 0; c < 5; ++c) out[c] = film[kThresholdChannels[c]].data();
  return visitField(context.data, [&](const auto& field) {
    using FieldT = std::decay_t<decltype(field)>;
    auto state = field.threadState();
    BoundaryScratch scratch;
    std::vector<RayInterval> intervals;
    unsigned long long samples = 0;
    forEachPixel(context, tile, [&](std::size_t i, const WorldRay& ray) {
      context.data.boundary->intervals(ray, view.clips, scratch, intervals);
      const auto sampler = field.raySampler(ray);
      ThresholdSearch<typename FieldT::RaySampler> search(sampler, desc);
      auto value = [&](double t, double&) {
        ++samples;
        return sampler.value(t);
      };
      auto march = [&](auto& sink) {
        for (const RayInterval& iv : intervals) {
          field.forEachSpan(sampler, iv, state, [&](double a, double b) {
            if (!search.found()) marchSpan(iv.t0, view.step, a, b, value, sink);
          });
          sink.endRun();
          if (search.found()) break;
        }
      };
      if (slab_) {
        // The first crossing among the owned segments; the nearest over all slabs wins.
        const RaySlab raySlab{slab_->normal.dot(ray.eye()), slab_->normal.dot(ray.dir()), slab_->lo,
                              slab_->hi};
        OwnedSegments<ThresholdSearch<typename FieldT::RaySampler>, false> owned(search, raySlab);
        march(owned);
      } else {
        march(search);
      }
      float* rgb = &film.rgb[3 * i];
      if (!search.found()) {
        for (int c = 0; c < 3; ++c) rgb[c] = float(view.color.background[c]);
        return;
      }
      const double t = search.hit();
      Vec3d g;
      const double v = sampler.value(t, g);
      Vec3d n = g.length() > 0 ? g / g.length() : -ray.dir();
      if (n.dot(ray.dir()) > 0) n = -n;  // face the viewer
      // Lambert plus a Blinn-Phong highlight; a headlight when the scene has no lights.
      double shade = desc.ambient, specular = 0;
      auto light = [&](const Vec3d& L, double w) {
        shade += w * std::max(0.0, n.dot(L));
        Vec3d h = L - ray.dir();
        if (h.length() > 0)
          specular += 0.3 * w * std::pow(std::max(0.0, n.dot(h / h.length())), 32);
      };
      if (view.lights.empty()) light(-ray.dir(), 1 - desc.ambient);
      for (const LightDesc& l : view.lights) light(l.direction, l.weight);
      float base[3];
      surfaceBaseColor(desc, view.normalization.density(v), base);
      for (int c = 0; c < 3; ++c) rgb[c] = float(std::min(1.0, base[c] * shade + specular));
      const double channel[5] = {t, 1, n.x(), n.y(), n.z()};
      for (int c = 0; c < 5; ++c) out[c][i] = float(channel[c]);
    });
    return samples;
  });
}

}  // namespace

std::unique_ptr<TileIntegrator> makeThresholdIntegrator(const OwnedSlab* slab) {
  return std::make_unique<ThresholdIntegrator>(slab ? std::optional<OwnedSlab>(*slab)
                                                    : std::nullopt);
}

}  // namespace fieldray
