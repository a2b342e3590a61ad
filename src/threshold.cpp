#include <cmath>

#include "fieldray/color_map.h"
#include "fieldray/modes.h"
#include "tiles.h"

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

template <class FieldT>
void thresholdTile(const Scene& scene, const FieldT& field, const Camera& camera,
                   const tbb::blocked_range2d<int>& tile, ThresholdImage& img) {
  auto state = field.threadState();
  BoundaryScratch scratch;
  std::vector<RayInterval> intervals;
  const ThresholdDesc& desc = scene.desc.threshold;
  for (int y = tile.rows().begin(); y < tile.rows().end(); ++y)
    for (int x = tile.cols().begin(); x < tile.cols().end(); ++x) {
      const std::size_t i = std::size_t(y) * img.width + x;
      const WorldRay ray = camera.pixelRay(x, y);
      scene.boundary->intervals(ray, scratch, intervals);
      const auto sampler = field.raySampler(ray);
      ThresholdSearch<typename FieldT::RaySampler> search(sampler, desc);
      auto value = [&](double t, double&) { return sampler.value(t); };
      for (const RayInterval& iv : intervals) {
        field.forEachSpan(sampler, iv, state, [&](double a, double b) {
          if (!search.found()) marchSpan(iv.t0, field.step, a, b, value, search);
        });
        search.endRun();
        if (search.found()) break;
      }
      float* rgb = &img.rgb[3 * i];
      if (!search.found()) {
        for (int c = 0; c < 3; ++c) rgb[c] = float(scene.desc.color.background[c]);
        continue;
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
      if (scene.desc.lights.empty()) light(-ray.dir(), 1 - desc.ambient);
      for (const LightDesc& l : scene.desc.lights) light(l.direction, l.weight);
      float base[3] = {float(desc.color[0]), float(desc.color[1]), float(desc.color[2])};
      if (desc.colorByValue)
        hsvToRgb(240 * (1 - normalizeDensity(v, field.lo, field.invSpan)), 0.75, 1, base);
      for (int c = 0; c < 3; ++c) rgb[c] = float(std::min(1.0, base[c] * shade + specular));
      img.Z[i] = float(t);
      img.A[i] = 1;
      img.Nx[i] = float(n.x());
      img.Ny[i] = float(n.y());
      img.Nz[i] = float(n.z());
    }
}

}  // namespace

ThresholdImage renderThreshold(const Scene& scene) {
  ThresholdImage img;
  img.width = scene.desc.image.width;
  img.height = scene.desc.image.height;
  const std::size_t n = std::size_t(img.width) * img.height;
  img.rgb.assign(3 * n, 0);
  for (auto* c : {&img.Z, &img.A, &img.Nx, &img.Ny, &img.Nz}) c->assign(n, 0);
  const Camera camera(scene.camera, img.width, img.height);
  parallelTiles(img.width, img.height, [&](const tbb::blocked_range2d<int>& tile) {
    std::visit([&](const auto& field) { thresholdTile(scene, field, camera, tile, img); },
               scene.field);
  });
  return img;
}

}  // namespace fieldray
