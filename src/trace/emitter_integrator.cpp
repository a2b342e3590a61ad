// The emitter (docs/design.md §1) as a tile integrator: camera ray → Embree intervals of S
// → the field's spans → PropertyIntegrator, per pixel, on code specialised per field type.
#include <algorithm>
#include <atomic>
#include <stdexcept>

#include "attribute_sampling.h"
#include "fieldray/field/owned_segments.h"
#include "fieldray/field/ray_march.h"
#include "fieldray/model/attribute_integrator.h"
#include "fieldray/util/error.h"
#include "tile_loop.h"

namespace fieldray {
namespace {

/// Per-thread state of one tile: Embree scratch, field traversal state, the integrator.
template <class FieldT>
struct EmitterTracer {
  const SceneData& data;
  const View& view;
  const FieldT& field;
  typename FieldT::ThreadState fieldState;
  BoundaryScratch boundaryScratch;
  std::vector<RayInterval> intervals;
  PropertyIntegrator integrator;
  // The attributes (docs/design.md §1b) ride on the integrator's samples; without attributes
  // the integrator is driven directly, as before.
  AttributeValuesAlongRay attributeValues;
  AttributeSink<PropertyIntegrator, AttributeValuesAlongRay> attributeSink;

  EmitterTracer(const SceneData& d, const View& v, const FieldT& f)
      : data(d),
        view(v),
        field(f),
        fieldState(f.threadState()),
        integrator(v.model.tau, v.model.gamma, v.phase.enabled()),
        attributeValues(d.attributes),
        attributeSink(integrator, integrator, attributeValues, attributeValues.count()) {
    integrator.recordRunEnds(d.drawsSurfaces);
  }

  template <class Sink>
  void integrate(const WorldRay& ray, Sink& sink) {
    if (view.phase.enabled()) {
      integrateEmitter<true>(field, ray, intervals, fieldState, view.step, view.normalization,
                             view.phase, sink);
    } else {
      integrateEmitter<false>(field, ray, intervals, fieldState, view.step, view.normalization,
                              view.phase, sink);
    }
  }

  /// The ray's properties; with `attributes`, also a.peak and a.mean of every attribute.
  PropertySet trace(const WorldRay& ray, AttributeValues* attributes = nullptr) {
    integrator.reset();
    data.boundary->intervals(ray, view.clips, boundaryScratch, intervals);
    const int count = attributeValues.count();
    if (attributes) std::fill(attributes, attributes + count, AttributeValues{});
    if (intervals.empty()) return {};
    if (attributes && count) {
      attributeValues.setRay(ray);
      attributeSink.reset();
      integrate(ray, attributeSink);
      const RayPartial whole = integrator.partial();
      for (int k = 0; k < count; ++k)
        attributes[k] = finishAttribute(whole, attributeSink.parts()[k]);
    } else {
      integrate(ray, integrator);
    }
    return integrator.finish();
  }

  /// This slab owner's part of the ray (docs/design.md §12), and with `attributes` the
  /// attributes' parts.
  RayPartial tracePartial(const WorldRay& ray, const OwnedSlab& slab,
                          AttributePartial* attributes = nullptr) {
    integrator.reset();
    const int count = attributeValues.count();
    if (attributes) std::fill(attributes, attributes + count, AttributePartial{});
    data.boundary->intervals(ray, view.clips, boundaryScratch, intervals);
    if (intervals.empty()) return {};
    const RaySlab raySlab{slab.normal.dot(ray.eye()), slab.normal.dot(ray.dir()), slab.lo, slab.hi};
    // The owned stretch [wa, wb) of the ray: where it is inside the slab.
    double wa = -HUGE_VAL, wb = HUGE_VAL;
    if (raySlab.ds != 0) {
      const double t0 = (slab.lo - raySlab.s0) / raySlab.ds,
                   t1 = (slab.hi - raySlab.s0) / raySlab.ds;
      wa = std::min(t0, t1), wb = std::max(t0, t1);
    } else if (!raySlab.owns(0)) {
      return {};
    }
    constexpr bool kSplit = FieldT::kSegmentPath == SegmentPath::ExactCells;
    OwnedSegments<PropertyIntegrator, kSplit> owned(integrator, raySlab);
    auto march = [&](auto& sink) {
      if (view.phase.enabled()) {
        integrateEmitter<true>(field, ray, intervals, fieldState, view.step, view.normalization,
                               view.phase, sink, wa, wb);
      } else {
        integrateEmitter<false>(field, ray, intervals, fieldState, view.step, view.normalization,
                                view.phase, sink, wa, wb);
      }
    };
    if (attributes && count) {
      attributeValues.setRay(ray);
      AttributeSink<decltype(owned), AttributeValuesAlongRay, SlabOwner> sink(
          owned, integrator, attributeValues, count, SlabOwner{&raySlab});
      march(sink);
      std::copy(sink.parts(), sink.parts() + count, attributes);
    } else {
      march(owned);
    }
    return integrator.partial();
  }

  /// Front-to-back composite of the drawn surfaces the last ray crossed with the field's
  /// light, which is spread along the ray as its intensity accumulates. Surfaces bound the
  /// runs of S, so the intensity in front of a surface is the total at the last run end.
  void compositeSurfaces(const WorldRay& ray, const PropertySet& p, float* const* surface,
                         std::size_t i) const {
    const auto& ends = integrator.runEnds();
    std::size_t e = 0;
    double T = 1, w = 0, before = 0, reached = 0;
    Vec3d color(0, 0, 0);
    for (const SurfaceCrossing& c : boundaryScratch.crossings) {
      const SurfaceStyle& style = data.surfaces[c.mesh];
      if (!style.draw || !unclipped(view.clips, ray(c.t))) continue;
      while (e < ends.size() && ends[e].t <= c.t + 1e-9 * (1 + c.t)) reached = ends[e++].intensity;
      if (p.I > 0) w += (reached - before) / p.I * T;
      before = reached;
      // A thin shaded layer: headlight shading shows the solid's shape from any side.
      const double shade =
          0.35 + 0.65 * std::abs(data.boundary->unitNormal(c.mesh, c.prim).dot(ray.dir()));
      color += style.color * (T * style.opacity * shade);
      T *= 1 - style.opacity;
    }
    w = p.I > 0 ? w + (p.I - before) / p.I * T : T;
    surface[0][i] = float(w);
    surface[1][i] = float(T);
    for (int c = 0; c < 3; ++c) surface[2 + c][i] = float(color[c]);
  }
};

}  // namespace

PropertyImage propertiesFromFilm(Film& film) {
  PropertyImage image;
  image.width = film.width();
  image.height = film.height();
  const auto properties = image.properties();
  for (std::size_t c = 0; c < kPropertyCount; ++c) *properties[c] = film.take(kPropertyChannels[c]);
  if (film.has(kSurfaceChannels[0])) {
    const auto surfaces = image.surfaces();
    for (std::size_t c = 0; c < surfaces.size(); ++c) *surfaces[c] = film.take(kSurfaceChannels[c]);
  }
  for (const std::string& name : film.names()) {
    const std::string attribute = attributeOfPeakChannel(name);
    if (attribute.empty()) continue;
    if (!film.has(attributeChannel(attribute, true))) continue;
    image.attributes.push_back(
        {attribute, film.take(name), film.take(attributeChannel(attribute, true))});
  }
  return image;
}

void EmitterIntegrator::addChannels(const RenderContext& context, Film& film) const {
  std::vector<std::pair<std::string, float>> channels;
  for (const char* name : kPropertyChannels) channels.emplace_back(name, 0.f);
  if (context.data.drawsSurfaces)
    for (int c = 0; c < 5; ++c) channels.emplace_back(kSurfaceChannels[c], c < 2 ? 1.f : 0.f);
  for (const AttributeField& a : context.data.attributes) {
    channels.emplace_back(attributeChannel(a.name, false), 0.f);
    channels.emplace_back(attributeChannel(a.name, true), 0.f);
  }
  film.add(channels);
}

unsigned long long EmitterIntegrator::renderTile(const RenderContext& context,
                                                 const PixelTile& tile, Film& film) const {
  float* property[kPropertyCount];
  for (std::size_t c = 0; c < kPropertyCount; ++c) property[c] = film[kPropertyChannels[c]].data();
  float* surface[5] = {};
  if (context.data.drawsSurfaces)
    for (int c = 0; c < 5; ++c) surface[c] = film[kSurfaceChannels[c]].data();
  const int attributeCount = int(context.data.attributes.size());
  float* attributeChannels[2 * kMaxAttributes];
  for (int k = 0; k < attributeCount; ++k)
    for (int m = 0; m < 2; ++m)
      attributeChannels[2 * k + m] =
          film[attributeChannel(context.data.attributes[k].name, m == 1)].data();
  return visitField(context.data, [&](const auto& field) {
    EmitterTracer<std::decay_t<decltype(field)>> tracer(context.data, context.view, field);
    AttributeValues attributes[kMaxAttributes];
    forEachPixel(context, tile, [&](std::size_t i, const WorldRay& ray) {
      const PropertySet p = tracer.trace(ray, attributeCount ? attributes : nullptr);
      for (std::size_t c = 0; c < kPropertyCount; ++c) property[c][i] = float(p.*kProperties[c].value);
      for (int k = 0; k < attributeCount; ++k) {
        attributeChannels[2 * k][i] = float(attributes[k].peak);
        attributeChannels[2 * k + 1][i] = float(attributes[k].mean);
      }
      if (surface[0]) tracer.compositeSurfaces(ray, p, surface, i);
    });
    return tracer.integrator.samples();
  });
}

std::vector<float> EmitterIntegrator::colour(const RenderContext& context, Film& film,
                                             PropertyImage& properties, ColorRanges& ranges,
                                             ColorDesc* used) const {
  properties = propertiesFromFilm(film);
  const View& view = context.view;
  return colorize(view.color, view.mode, view.xray, properties, ranges,
                  legendUnitsOf(context.data, context.view), used);
}

void EmitterIntegrator::develop(const RenderContext& context, Film& film,
                                RenderedImage& image) const {
  PropertyImage properties;
  ColorRanges ranges;
  ColorDesc used;
  image.rgb = colour(context, film, properties, ranges, &used);
  addColorMetadata(image.metadata, context.view.sceneJson, used, ranges);
  if (context.view.mode == Mode::Emitter)
    image.warnings = flatChannelWarnings(used, ranges, properties);
  addLegendMetadata(image.metadata, context.view.mode, context.view.xray, used, ranges,
                    legendUnitsOf(context.data, context.view), context.view.image.width,
                    context.view.image.height);
  const auto values = properties.properties();
  for (std::size_t c = 0; c < kPropertyCount; ++c)
    image.channels.emplace_back(kPropertyChannels[c], std::move(*values[c]));
  if (properties.hasSurfaces()) {
    const auto surfaces = properties.surfaces();
    for (std::size_t c = 0; c < surfaces.size(); ++c)
      image.channels.emplace_back(kSurfaceChannels[c], std::move(*surfaces[c]));
  }
  for (AttributeChannels& a : properties.attributes) {
    image.channels.emplace_back(attributeChannel(a.name, false), std::move(a.peak));
    image.channels.emplace_back(attributeChannel(a.name, true), std::move(a.mean));
  }
}

std::vector<RayPartial> renderPartials(const SceneData& data, const View& view,
                                       const OwnedSlab& slab, RenderStats* stats,
                                       std::vector<AttributePartial>* attributeParts) {
  if (data.drawsSurfaces)
    throw InputError("", "bounds", "drawn surfaces are not composited across ranks");
  const RenderContext context{data, view, Camera(view.camera, view.image.width, view.image.height)};
  std::vector<RayPartial> parts(std::size_t(view.image.width) * view.image.height);
  const std::size_t attributeCount = attributeParts ? data.attributes.size() : 0;
  if (attributeParts) attributeParts->assign(parts.size() * attributeCount, {});
  std::atomic<unsigned long long> samples{0};
  forEachTile(context, [&](const PixelTile& tile) {
    samples += visitField(data, [&](const auto& field) {
      EmitterTracer<std::decay_t<decltype(field)>> tracer(data, view, field);
      forEachPixel(context, tile, [&](std::size_t i, const WorldRay& ray) {
        parts[i] = tracer.tracePartial(
            ray, slab, attributeCount ? attributeParts->data() + i * attributeCount : nullptr);
      });
      return tracer.integrator.samples();
    });
  });
  if (stats) *stats = {parts.size(), samples.load()};
  return parts;
}

RenderedImage developPartials(const SceneData& data, const View& view,
                              const std::vector<RayPartial>& parts,
                              const std::vector<AttributePartial>& attributeParts) {
  const RenderContext context{data, view, Camera(view.camera, view.image.width, view.image.height)};
  Film film(view.image.width, view.image.height);
  const EmitterIntegrator emitter;
  emitter.addChannels(context, film);
  float* property[kPropertyCount];
  for (std::size_t c = 0; c < kPropertyCount; ++c) property[c] = film[kPropertyChannels[c]].data();
  const std::size_t attributeCount = data.attributes.size();
  if (attributeParts.size() != parts.size() * attributeCount)
    throw std::logic_error("developPartials: one part per pixel and attribute");
  std::vector<float*> attributeChannels;
  for (const AttributeField& a : data.attributes)
    for (bool mean : {false, true})
      attributeChannels.push_back(film[attributeChannel(a.name, mean)].data());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PropertySet p = finishPartial(parts[i], view.model.tau, view.phase.enabled());
    for (std::size_t c = 0; c < kPropertyCount; ++c) property[c][i] = float(p.*kProperties[c].value);
    for (std::size_t k = 0; k < attributeCount; ++k) {
      const AttributeValues a = finishAttribute(parts[i], attributeParts[i * attributeCount + k]);
      attributeChannels[2 * k][i] = float(a.peak);
      attributeChannels[2 * k + 1][i] = float(a.mean);
    }
  }
  return developFilm(context, emitter, film);
}

PropertySet traceRay(const Scene& scene, const WorldRay& ray) {
  return visitField(*scene.data, [&](const auto& field) {
    EmitterTracer<std::decay_t<decltype(field)>> tracer(*scene.data, scene.view, field);
    return tracer.trace(ray);
  });
}

}  // namespace fieldray
