// Empty-space skipping for sparse VDB grids: the spans of a ray that pass through leaf nodes
// of the grid's active topology, found by a hierarchical DDA from the root's children down to
// the leaves (OpenVDB's DDA and VolumeHDDA, with each lower node's leaf steps clipped to the box
// of its leaves: src/io/vdb/vdb_active_spans.cpp). The topology is first dilated by one voxel in
// all 26 directions, so every point where trilinear interpolation can read an active voxel lies
// inside a span; outside the spans all eight corners are background and ρ is constant.
//
// An interface: the OpenVDB tree and its walk live in the VDB module
// (src/io/vdb/vdb_active_spans.cpp, built into libfieldray_vdb.so; docs/design.md §6
// "Start-up"), so the core never links libopenvdb. One virtual call per ray and interval.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

class ActiveSpans {
 public:
  /// Per-thread traversal state (a tree accessor and the DDA's).
  class Traversal {
   public:
    virtual ~Traversal() = default;
    /// Replaces `out` by the active spans of the local-index ray o + t d within [t0, t1].
    virtual void spans(const Vec3d& o, const Vec3d& d, double t0, double t1,
                       std::vector<RayInterval>& out) = 0;
  };

  /// A traversal held by value, one per thread.
  class Walker {
   public:
    explicit Walker(std::unique_ptr<Traversal> traversal) : traversal_(std::move(traversal)) {}
    void spans(const Vec3d& o, const Vec3d& d, double t0, double t1,
               std::vector<RayInterval>& out) {
      traversal_->spans(o, d, t0, t1, out);
    }

   private:
    std::unique_ptr<Traversal> traversal_;
  };

  virtual ~ActiveSpans() = default;
  Walker walker() const { return Walker(newTraversal()); }

 protected:
  virtual std::unique_ptr<Traversal> newTraversal() const = 0;
};

}  // namespace fieldray
