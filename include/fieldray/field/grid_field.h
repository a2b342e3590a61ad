// A field sampled on a lattice of voxels, trilinear between them: GridField holds a dense
// lattice over its extent (raw, NRRD, SEG-Y … and VDBs on request), SparseGridField reads a
// VDB's leaf buffers in place (leaf_samples.h), with the memory of the VDB tree.
// Both may carry the HDDA active-span finder that skips empty space. Spaces: "index" is the
// samples' own index space (GridField: 0 … n−1 per axis; SparseGridField: the VDB's index
// coordinates), "world" is the fitted world of docs/design.md §2 in which rays live.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fieldray/field/active_spans.h"
#include "fieldray/field/dense_samples.h"
#include "fieldray/field/field.h"
#include "fieldray/field/field_info.h"
#include "fieldray/field/leaf_samples.h"
#include "fieldray/field/ray_march.h"
#include "fieldray/math/affine.h"

namespace fieldray {

template <class Samples>
class LatticeField {
 public:
  Samples samples;
  Affine worldFromIndex, indexFromWorld;
  Vec3d extentMin{0, 0, 0};  ///< the extent in index space is [extentMin, extentMax]
  Vec3d extentMax{1, 1, 1};
  ValueRange valueRange;         ///< the data's range: the default normalisation
  Mat3d worldGradientFromIndex;  ///< ∇v(world) = worldGradientFromIndex · ∇v(local index)
  std::shared_ptr<const ActiveSpans> activeSpans;  ///< null: march the whole extent
  FieldInfo info;  ///< the file's frame (world here is the file's own until the fit)

  /// Sets indexFromWorld and worldGradientFromIndex from worldFromIndex.
  void finalize();
  /// The world step of the sampling lattice: `fraction` of the smallest voxel spacing.
  double latticeStep(double fraction) const { return fraction * minSpacing_; }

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

  /// Reads the field along one ray: raw values v(t) and their world gradient.
  class RaySampler {
   public:
    RaySampler(const LatticeField& f, const WorldRay& ray)
        : field_(&f),
          o_(f.indexFromWorld.apply(ray.eye())),
          d_(f.indexFromWorld.applyLinear(ray.dir())) {}
    // Inlined by force into the march loop, as the integrator's steps are (ray_march.h).
    [[gnu::always_inline]] double value(double t) const {
      return field_->samples.sample(o_ + d_ * t, cache_);
    }
    double value(double t, Vec3d& worldGradient) const {
      Vec3d g;
      const double v = field_->samples.sample(o_ + d_ * t, g, cache_);
      worldGradient = field_->worldGradientFromIndex * g;
      return v;
    }
    const Vec3d& indexOrigin() const { return o_; }
    const Vec3d& indexDirection() const { return d_; }  ///< unnormalised: t stays world t

   private:
    const LatticeField* field_;
    Vec3d o_, d_;
    mutable typename Samples::Cache cache_;
  };
  RaySampler raySampler(const WorldRay& ray) const { return RaySampler(*this, ray); }

  /// Calls march(a, b) for the parts of interval `iv` that need sampling, front to back.
  /// With HDDA, outside the active spans v is the background's, so the interval's ends and
  /// the spans' ends join them exactly with constant segments.
  template <class MarchFn>
  void forEachSpan(const RaySampler& sampler, const RayInterval& iv, ThreadState& state,
                   MarchFn&& march) const {
    if (!state.walker) {
      march(iv.t0, iv.t1);
      return;
    }
    state.walker->spans(sampler.indexOrigin(), sampler.indexDirection(), iv.t0, iv.t1, state.spans);
    march(iv.t0, iv.t0);
    for (const RayInterval& span : state.spans) march(span.t0, span.t1);
    march(iv.t1, iv.t1);
  }

  /// Sampled on a lattice: the generic marchSpan integrates it (field.h).
  static constexpr SegmentPath kSegmentPath = SegmentPath::Lattice;

 private:
  double minSpacing_ = 1;  ///< world units
};

using GridField = LatticeField<DenseSamples>;
using SparseGridField = LatticeField<LeafSamples>;
extern template class LatticeField<DenseSamples>;
extern template class LatticeField<LeafSamples>;

}  // namespace fieldray
