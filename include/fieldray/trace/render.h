// Rendering a view of loaded data: the one TBB tile loop runs the view's mode integrator
// (tile_integrator.h) over 16×16 tiles into one Film, then the integrator develops the film
// into the image (colour, the channels written to .exr, metadata). Pixels are independent,
// so the image is bit-identical for any thread count.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "fieldray/io/image/image_io.h"
#include "fieldray/model/attribute_integrator.h"
#include "fieldray/model/integrator.h"
#include "fieldray/trace/film.h"
#include "fieldray/trace/render_inputs.h"

namespace fieldray {

struct LegendUnits;

class TileIntegrator;

/// Work done by a render.
struct RenderStats {
  unsigned long long rays = 0, samples = 0;
};

/// One rendered image in any mode, before it is written.
struct RenderedImage {
  int width = 0, height = 0;
  std::vector<float> rgb;                                            ///< interleaved
  std::vector<std::pair<std::string, std::vector<float>>> channels;  ///< written to .exr
  ImageMetadata metadata;
  /// For the user, once per image: what the colour phase found wrong (a colour range that no
  /// visible value reaches, so the channel is flat).
  std::vector<std::string> warnings;
  /// The channel named `name` (M, D, I, C, A, …), row-major, y down; std::out_of_range when
  /// the mode has none of that name.
  const std::vector<float>& channel(const std::string& name) const;
};

/// Writes `image` (its colour, channels and metadata) to every path, all or nothing.
void writeRendered(const RenderedImage& image, const std::vector<std::string>& paths);

/// The film of `integrator` over the view's image.
Film renderFilm(const SceneData& data, const View& view, const TileIntegrator& integrator,
                const ProgressFn& progress = {}, RenderStats* stats = nullptr);

/// The view rendered in its mode and developed.
RenderedImage renderImage(const SceneData& data, const View& view, const ProgressFn& progress = {},
                          RenderStats* stats = nullptr);

/// One rank's slab of the fitted world: lo ≤ normal·x < hi (docs/design.md §12).
struct OwnedSlab {
  Vec3d normal{0, 0, 1};
  double lo = -HUGE_VAL, hi = HUGE_VAL;
};

/// The emitter's part of every pixel's ray that `slab` owns (row-major, width × height); the
/// parts of all slabs composite (compositeFrontToBack) to the whole rays. With
/// `attributeParts`: also the attributes' parts (docs/design.md §1b), pixel-major, one per
/// attribute of data (compositeAttributes joins them).
std::vector<RayPartial> renderPartials(const SceneData& data, const View& view,
                                       const OwnedSlab& slab, RenderStats* stats = nullptr,
                                       std::vector<AttributePartial>* attributeParts = nullptr);

/// The emitter's image (as renderImage makes it) from every pixel's composite part and, when
/// data has attributes, their composite parts (pixel-major, as renderPartials gives them).
RenderedImage developPartials(const SceneData& data, const View& view,
                              const std::vector<RayPartial>& parts,
                              const std::vector<AttributePartial>& attributeParts = {});

/// A surface mode's share of one slab (threshold; slices without the emitter): the image
/// renderImage makes, with a hit (A = 1, Z = t) only where the slab owns it (the first crossing
/// among its own segments; a plane point inside it); per pixel the nearest hit over all slabs
/// is the single-process pixel (every channel and colour).
RenderedImage renderNearestHitSlab(const SceneData& data, const View& view, const OwnedSlab& slab);

/// A rendered image's channel by name, or null.
/// What ρ and the lengths of a render of `view` stand for (colorize.h): the legend's units, and
/// the field's sign for the automatic look. `worldPerFitted`: 1 / the data's fit scale.
LegendUnits legendUnitsOf(const View& view, double worldPerFitted = 1);
/// The same for a render of `data`: its fit, and the field's name and units for the caption.
LegendUnits legendUnitsOf(const SceneData& data, const View& view);

const std::vector<float>* findChannel(const RenderedImage& image, const std::string& name);

/// The properties M, D, I, C, A (with the surface and attribute channels) of an emitter or
/// x-ray image, copied for the colour phase again; InputError(file, "mode") for threshold and
/// slice images, which are shaded as they are traced.
PropertyImage propertiesOfImage(const RenderedImage& image, const std::string& file);

/// The film of the scene's mode (tests).
Film renderFilm(const Scene& scene);

/// The emitter's properties M, D, I, C, A (and surface channels) of a scene in any mode.
PropertyImage renderProperties(const Scene& scene, const ProgressFn& progress = {},
                               RenderStats* stats = nullptr);

/// The emitter properties of one ray (the emitter's loop body, for tests).
PropertySet traceRay(const Scene& scene, const WorldRay& ray);

}  // namespace fieldray
