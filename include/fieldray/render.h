// The render loop: TBB tiles the image; each tile dispatches once on the field type and runs
// a loop specialised for it: camera ray → Embree intervals of S → field traversal → integrator.
// Pixels are independent, so the image is bit-identical for any thread count.
#pragma once

#include <functional>

#include "fieldray/property_image.h"
#include "fieldray/scene.h"

namespace fieldray {

/// Called with the fraction of pixels done, from any thread (the callee synchronises).
using ProgressFn = std::function<void(double)>;

/// Work done by a render.
struct RenderStats {
  unsigned long long rays = 0, samples = 0;
};

PropertyImage renderProperties(const Scene& scene, const ProgressFn& progress = {},
                               RenderStats* stats = nullptr);

/// The properties of one camera ray (the loop body of renderProperties, for tests).
PropertySet traceRay(const Scene& scene, const WorldRay& ray);

}  // namespace fieldray
