#include "fieldray/render.h"

#include <atomic>
#include <cmath>

#include "tiles.h"

namespace fieldray {
namespace {

/// Per-thread state of one tile: Embree scratch, field traversal state, the integrator.
template <class FieldT>
struct Tracer {
  const Scene& scene;
  const FieldT& field;
  typename FieldT::ThreadState fieldState;
  BoundaryScratch boundaryScratch;
  std::vector<RayInterval> intervals;
  PropertyIntegrator integrator;

  Tracer(const Scene& s, const FieldT& f)
      : scene(s),
        field(f),
        fieldState(f.threadState()),
        integrator(s.desc.model.tau, s.desc.model.gamma, s.phase.enabled()) {
    integrator.recordRunEnds(s.drawsSurfaces);
  }

  PropertySet trace(const WorldRay& ray) {
    integrator.reset();
    scene.boundary->intervals(ray, boundaryScratch, intervals);
    if (scene.phase.enabled()) {
      integrateEmitter<true>(field, ray, intervals, fieldState, scene.phase, integrator);
    } else {
      integrateEmitter<false>(field, ray, intervals, fieldState, scene.phase, integrator);
    }
    return intervals.empty() ? PropertySet{} : integrator.finish();
  }

  /// Front-to-back composite of the drawn surfaces the last ray crossed with the field's
  /// light, which is spread along the ray as its intensity accumulates. Surfaces bound the
  /// runs of S, so the intensity in front of a surface is the total at the last run end.
  void compositeSurfaces(const WorldRay& ray, const PropertySet& p, PropertyImage& image,
                         std::size_t i) const {
    const auto& ends = integrator.runEnds();
    std::size_t e = 0;
    double T = 1, w = 0, before = 0, reached = 0;
    Vec3d color(0, 0, 0);
    for (const SurfaceCrossing& c : boundaryScratch.crossings) {
      const SurfaceStyle& style = scene.surfaces[c.mesh];
      if (!style.draw || !scene.boundary->unclipped(ray(c.t))) continue;
      while (e < ends.size() && ends[e].t <= c.t + 1e-9 * (1 + c.t)) reached = ends[e++].intensity;
      if (p.I > 0) w += (reached - before) / p.I * T;
      before = reached;
      // A thin shaded layer: headlight shading shows the solid's shape from any side.
      const double shade =
          0.35 + 0.65 * std::abs(scene.boundary->unitNormal(c.mesh, c.prim).dot(ray.dir()));
      color += style.color * (T * style.opacity * shade);
      T *= 1 - style.opacity;
    }
    w = p.I > 0 ? w + (p.I - before) / p.I * T : T;
    image.surfaceW[i] = float(w);
    image.surfaceT[i] = float(T);
    image.surfaceR[i] = float(color[0]);
    image.surfaceG[i] = float(color[1]);
    image.surfaceB[i] = float(color[2]);
  }
};

/// Renders one tile; returns the samples taken.
template <class FieldT>
unsigned long long renderTile(const Scene& scene, const FieldT& field, const Camera& camera,
                              const tbb::blocked_range2d<int>& tile, PropertyImage& image) {
  Tracer<FieldT> tracer(scene, field);
  for (int y = tile.rows().begin(); y < tile.rows().end(); ++y) {
    for (int x = tile.cols().begin(); x < tile.cols().end(); ++x) {
      const WorldRay ray = camera.pixelRay(x, y);
      const PropertySet p = tracer.trace(ray);
      const std::size_t i = std::size_t(y) * image.width + x;
      image.M[i] = float(p.M);
      image.D[i] = float(p.D);
      image.I[i] = float(p.I);
      image.C[i] = float(p.C);
      image.A[i] = float(p.A);
      if (scene.drawsSurfaces) tracer.compositeSurfaces(ray, p, image, i);
    }
  }
  return tracer.integrator.samples();
}

}  // namespace

PropertyImage renderProperties(const Scene& scene, const ProgressFn& progress, RenderStats* stats) {
  const int width = scene.desc.image.width, height = scene.desc.image.height;
  PropertyImage image(width, height);
  if (scene.drawsSurfaces) image.addSurfaceChannels();
  const Camera camera(scene.camera, width, height);
  std::atomic<std::size_t> done{0};
  std::atomic<unsigned long long> samples{0};
  const double total = double(width) * height;
  parallelTiles(width, height, [&](const tbb::blocked_range2d<int>& tile) {
    samples +=
        std::visit([&](const auto& field) { return renderTile(scene, field, camera, tile, image); },
                   scene.field);
    const std::size_t n = done += tile.rows().size() * tile.cols().size();
    if (progress) progress(n / total);
  });
  if (stats) *stats = {std::size_t(width) * height, samples.load()};
  return image;
}

PropertySet traceRay(const Scene& scene, const WorldRay& ray) {
  return std::visit(
      [&](const auto& field) {
        Tracer<std::decay_t<decltype(field)>> tracer(scene, field);
        return tracer.trace(ray);
      },
      scene.field);
}

}  // namespace fieldray
