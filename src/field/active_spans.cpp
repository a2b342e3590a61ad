#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/RayIntersector.h>

#include "active_spans_vdb.h"

namespace fieldray {

using SpanIntersector = openvdb::tools::VolumeRayIntersector<openvdb::BoolGrid, /*leaf level*/ 0>;

struct ActiveSpans::Topology {
  openvdb::BoolGrid::Ptr dilated;
  std::unique_ptr<SpanIntersector> master;  // copies made per thread share its tree
  Vec3d localOrigin;
};

struct ActiveSpans::Walker::Impl {
  SpanIntersector intersector;
  Vec3d localOrigin;
  std::vector<openvdb::math::Ray<double>::TimeSpan> hits;
};

ActiveSpans::ActiveSpans(std::shared_ptr<const Topology> topology)
    : topology_(std::move(topology)) {}

ActiveSpans::Walker::Walker(const Topology& topology)
    : impl_(new Impl{SpanIntersector(*topology.master), topology.localOrigin, {}}) {}
ActiveSpans::Walker::~Walker() = default;
ActiveSpans::Walker::Walker(Walker&&) noexcept = default;
ActiveSpans::Walker& ActiveSpans::Walker::operator=(Walker&&) noexcept = default;

void ActiveSpans::Walker::spans(const Vec3d& o, const Vec3d& d, double t0, double t1,
                                std::vector<RayInterval>& out) {
  out.clear();
  // The direction is left unnormalised so t stays the world ray parameter.
  const openvdb::math::Ray<double> indexRay(o + impl_->localOrigin, d, t0, t1);
  if (!impl_->intersector.setIndexRay(indexRay)) return;
  impl_->hits.clear();
  impl_->intersector.hits(impl_->hits);
  for (const auto& span : impl_->hits) {
    const double a = std::max(span.t0, t0), b = std::min(span.t1, t1);
    if (b <= a) continue;
    if (!out.empty() && a <= out.back().t1) {
      out.back().t1 = std::max(out.back().t1, b);
    } else {
      out.push_back({a, b});
    }
  }
}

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
  auto topology = std::make_shared<ActiveSpans::Topology>();
  topology->dilated = std::move(dilated);
  topology->master = std::make_unique<SpanIntersector>(*topology->dilated);
  topology->localOrigin = Vec3d(localOrigin.x(), localOrigin.y(), localOrigin.z());
  return std::make_unique<ActiveSpans>(std::move(topology));
}

}  // namespace fieldray
