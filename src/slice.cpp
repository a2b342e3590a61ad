#include <cmath>
#include <limits>

#include "fieldray/color_map.h"
#include "fieldray/modes.h"
#include "tiles.h"

namespace fieldray {
namespace {

template <class FieldT>
void sliceTile(const Scene& scene, const FieldT& field, const Camera& camera,
               const tbb::blocked_range2d<int>& tile, SliceImage& img) {
  BoundaryScratch scratch;
  std::vector<RayInterval> intervals;
  const SliceDesc& desc = scene.desc.slices;
  const double lo = desc.range ? desc.range->lo : scene.rangeLo;
  const double hi = desc.range ? desc.range->hi : scene.rangeHi;
  const double invSpan = hi > lo ? 1 / (hi - lo) : 0;
  for (int y = tile.rows().begin(); y < tile.rows().end(); ++y)
    for (int x = tile.cols().begin(); x < tile.cols().end(); ++x) {
      const std::size_t i = std::size_t(y) * img.width + x;
      const WorldRay ray = camera.pixelRay(x, y);
      scene.boundary->intervals(ray, scratch, intervals);
      // The nearest plane point that lies in S (extent ∩ bounds, clip planes applied).
      double best = std::numeric_limits<double>::infinity();
      const FittedPlane* bestPlane = nullptr;
      for (const FittedPlane& p : scene.slicePlanes) {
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
      float* rgb = &img.rgb[3 * i];
      if (!bestPlane) {
        for (int c = 0; c < 3; ++c) rgb[c] = float(scene.desc.color.background[c]);
        continue;
      }
      const double v = field.raySampler(ray).value(best);
      const double shade =
          0.65 + 0.35 * std::abs(bestPlane->normal.dot(ray.dir()));  // orientation cue
      const double x01 = normalizeDensity(v, lo, invSpan);
      if (desc.hue) {
        hsvToRgb(240 * (1 - x01), 1, shade, rgb);
      } else {
        for (int c = 0; c < 3; ++c) rgb[c] = float(x01 * shade);
      }
      img.V[i] = float(v);
      img.Z[i] = float(best);
      img.A[i] = 1;
    }
}

}  // namespace

SliceImage renderSlices(const Scene& scene) {
  SliceImage img;
  img.width = scene.desc.image.width;
  img.height = scene.desc.image.height;
  const std::size_t n = std::size_t(img.width) * img.height;
  img.rgb.assign(3 * n, 0);
  for (auto* c : {&img.V, &img.Z, &img.A}) c->assign(n, 0);
  const Camera camera(scene.camera, img.width, img.height);
  parallelTiles(img.width, img.height, [&](const tbb::blocked_range2d<int>& tile) {
    std::visit([&](const auto& field) { sliceTile(scene, field, camera, tile, img); }, scene.field);
  });
  return img;
}

}  // namespace fieldray
