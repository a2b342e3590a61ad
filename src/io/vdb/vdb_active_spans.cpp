// ActiveSpans over an OpenVDB grid (fieldray/field/active_spans.h): OpenVDB's hierarchical DDA
// over the dilated topology, at leaf level.
#include "vdb_active_spans.h"

#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/RayIntersector.h>

namespace fieldray::vdb {
namespace {

using SpanIntersector = openvdb::tools::VolumeRayIntersector<openvdb::BoolGrid, /*leaf level*/ 0>;

class VdbTraversal final : public ActiveSpans::Traversal {
 public:
  VdbTraversal(const SpanIntersector& master, const Vec3d& localOrigin)
      : intersector_(master), localOrigin_(localOrigin) {}

  void spans(const Vec3d& o, const Vec3d& d, double t0, double t1,
             std::vector<RayInterval>& out) override {
    out.clear();
    // The direction is left unnormalised so t stays the world ray parameter.
    const openvdb::math::Ray<double> indexRay(o + localOrigin_, d, t0, t1);
    if (!intersector_.setIndexRay(indexRay)) return;
    hits_.clear();
    intersector_.hits(hits_);
    for (const auto& span : hits_) {
      const double a = std::max(span.t0, t0), b = std::min(span.t1, t1);
      if (b <= a) continue;
      if (!out.empty() && a <= out.back().t1) {
        out.back().t1 = std::max(out.back().t1, b);
      } else {
        out.push_back({a, b});
      }
    }
  }

 private:
  SpanIntersector intersector_;  // a copy: its tree accessor is per thread
  Vec3d localOrigin_;
  std::vector<openvdb::math::Ray<double>::TimeSpan> hits_;
};

class VdbActiveSpans final : public ActiveSpans {
 public:
  VdbActiveSpans(openvdb::BoolGrid::Ptr dilated, const Vec3d& localOrigin)
      : dilated_(std::move(dilated)), master_(*dilated_), localOrigin_(localOrigin) {}

 protected:
  std::unique_ptr<Traversal> newTraversal() const override {
    return std::make_unique<VdbTraversal>(master_, localOrigin_);
  }

 private:
  openvdb::BoolGrid::Ptr dilated_;
  SpanIntersector master_;  // copies made per thread share its tree
  Vec3d localOrigin_;
};

}  // namespace

openvdb::BoolGrid::Ptr dilatedTopology(const openvdb::FloatGrid& grid) {
  auto dilated = openvdb::BoolGrid::create(false);
  dilated->setTransform(grid.transform().copy());
  dilated->tree().topologyUnion(grid.tree());
  openvdb::tools::dilateActiveValues(dilated->tree(), 1, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                     openvdb::tools::EXPAND_TILES);
  return dilated;
}

std::unique_ptr<ActiveSpans> makeActiveSpans(const openvdb::FloatGrid& grid,
                                             const openvdb::Coord& localOrigin) {
  return makeActiveSpans(dilatedTopology(grid), localOrigin);
}

std::unique_ptr<ActiveSpans> makeActiveSpans(openvdb::BoolGrid::Ptr dilated,
                                             const openvdb::Coord& localOrigin) {
  if (!dilated->hasUniformVoxels()) return nullptr;
  const Vec3d origin(localOrigin.x(), localOrigin.y(), localOrigin.z());
  return std::make_unique<VdbActiveSpans>(std::move(dilated), origin);
}

}  // namespace fieldray::vdb
