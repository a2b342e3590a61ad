// Empty-space skipping for sparse VDB grids: the spans of a ray that pass through leaf nodes
// of the grid's active topology, found by OpenVDB's hierarchical DDA (VolumeRayIntersector at
// leaf level). The topology is first dilated by one voxel in all 26 directions, so every
// point where trilinear interpolation can read an active voxel lies inside a span; outside
// the spans all eight corners are background and ρ is constant.
//
// The OpenVDB tree stays behind a pimpl, so only active_spans.cpp and the VDB loader include
// OpenVDB's tools headers (keeps the build fast).
#pragma once

#include <memory>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

class ActiveSpans {
 public:
  struct Topology;  // the dilated OpenVDB topology (defined in active_spans.cpp)

  explicit ActiveSpans(std::shared_ptr<const Topology> topology);

  /// Per-thread traversal state (holds a copy of the intersector and its tree accessor).
  class Walker {
   public:
    explicit Walker(const Topology& topology);
    ~Walker();
    Walker(Walker&&) noexcept;
    Walker& operator=(Walker&&) noexcept;
    /// Replaces `out` by the active spans of the local-index ray o + t d within [t0, t1].
    void spans(const Vec3d& o, const Vec3d& d, double t0, double t1, std::vector<RayInterval>& out);

   private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
  };

  Walker walker() const { return Walker(*topology_); }

 private:
  std::shared_ptr<const Topology> topology_;
};

}  // namespace fieldray
