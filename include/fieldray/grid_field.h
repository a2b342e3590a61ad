// A field sampled on a grid (raw dense data or a VDB), held as a dense lattice over its
// extent for leaf-free, branch-light trilinear sampling, plus (VDB only) the HDDA active-span
// finder that skips empty space. Spaces: "local index" is the lattice's own index space
// (0 … n−1 on each axis), "world" is the fitted world of DESIGN §2 in which rays live.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fieldray/active_spans.h"
#include "fieldray/affine.h"
#include "fieldray/dense_samples.h"
#include "fieldray/phase_function.h"
#include "fieldray/ray_march.h"

namespace fieldray {

class GridField {
 public:
  DenseSamples samples;
  Affine worldFromIndex, indexFromWorld;
  Vec3d extentMax{1, 1, 1};  ///< extent in local index space is [0, extentMax]
  double lo = 0, invSpan = 1;  ///< normalisation (DESIGN §1)
  double step = 1;             ///< sampling step in world units
  Mat3d gradientFromIndex;     ///< ∇ρ(world) = gradientFromIndex · ∇v(local index)
  std::shared_ptr<const ActiveSpans> activeSpans;  ///< null: march the whole extent

  /// Sets indexFromWorld, gradientFromIndex and step from worldFromIndex and `stepFraction`
  /// (a fraction of the smallest voxel spacing).
  void finalize(double stepFraction);

  TriangleMesh extentMesh() const;

  struct ThreadState {
    std::optional<ActiveSpans::Walker> walker;
    std::vector<RayInterval> spans;
  };
  ThreadState threadState() const {
    ThreadState s;
    if (activeSpans) s.walker.emplace(activeSpans->walker());
    return s;
  }

  template <bool kPhase>
  void integrate(const WorldRay& ray, const std::vector<RayInterval>& intervals, ThreadState& state,
                 const PhaseFunction& phase, PropertyIntegrator& integrator) const {
    const Vec3d o = indexFromWorld.apply(ray.eye());
    const Vec3d d = indexFromWorld.applyLinear(ray.dir());  // unnormalised: t stays world t
    auto density = [&](double t, double& j) {
      const Vec3d p = o + d * t;
      if constexpr (kPhase) {
        Vec3d g;
        const double v = samples.sample(p, g);
        j = phase(gradientFromIndex * g);
        return normalizeDensity(v, lo, invSpan);
      } else {
        return normalizeDensity(samples.sample(p), lo, invSpan);
      }
    };
    for (const RayInterval& iv : intervals) {
      if (state.walker) {
        // Outside the active spans ρ is the background's, so the interval's ends and the
        // spans' ends join them exactly with constant segments.
        state.walker->spans(o, d, iv.t0, iv.t1, state.spans);
        marchSpan(iv.t0, step, iv.t0, iv.t0, density, integrator);
        for (const RayInterval& span : state.spans)
          marchSpan(iv.t0, step, span.t0, span.t1, density, integrator);
        marchSpan(iv.t0, step, iv.t1, iv.t1, density, integrator);
      } else {
        marchSpan(iv.t0, step, iv.t0, iv.t1, density, integrator);
      }
      integrator.endRun();
    }
  }
};

}  // namespace fieldray
