// The integration set S of docs/design.md §1 for one ray: the Embree scene of every closed
// surface that bounds it (the image extent, mesh 0, then the bounding meshes), cut by the
// view's clip planes. The scene is loaded data (shared by every view); clip planes are per view.
// One traversal per ray collects every crossing through an intersection-context filter that records
// and rejects each hit; the crossings are refined in double precision against their triangle's
// plane, sorted, de-duplicated (Embree reports a ray through a shared edge or vertex once per
// triangle), classified entry/exit by the sign of d·n, and swept with a depth count per mesh,
// so a ray that starts inside a mesh is right.
#pragma once

#include <embree3/rtcore.h>

#include <array>
#include <cstdint>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

/// One crossing of a ray with a mesh surface.
struct SurfaceCrossing {
  double t;
  std::uint32_t mesh, prim;
  bool entering;
};

/// Per-thread storage reused across rays by BoundaryScene::intervals.
struct BoundaryScratch {
  struct RawHit {
    unsigned geomID, primID;
  };
  std::vector<RawHit> raw;
  std::vector<SurfaceCrossing> crossings;
  std::vector<int> depth;
};

/// Owns an Embree device (RAII, not copyable).
class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice get() const { return device_; }

 private:
  RTCDevice device_;
};

class BoundaryScene {
 public:
  enum class Side { Inside, Outside };

  BoundaryScene();
  ~BoundaryScene();
  BoundaryScene(const BoundaryScene&) = delete;
  BoundaryScene& operator=(const BoundaryScene&) = delete;

  /// Adds a closed mesh; S keeps the part of each ray on `side` of it. Returns its index.
  /// Call before commit().
  std::uint32_t addMesh(const TriangleMesh& mesh, Side side);
  void commit();

  /// Replaces `out` by the intervals of `ray` (t >= 0) inside S, front to back, with every
  /// clip plane applied. Afterwards scratch.crossings holds every surface crossing of the ray
  /// (t >= 0), sorted.
  void intervals(const WorldRay& ray, const std::vector<ClipPlane>& clips, BoundaryScratch& scratch,
                 std::vector<RayInterval>& out) const;
  /// The outward unit normal of a mesh triangle (zero for a degenerate one).
  Vec3d unitNormal(std::uint32_t mesh, std::uint32_t prim) const;

 private:
  struct Plane {
    Vec3d normal;   // outward, unnormalised
    double offset;  // normal · v0
  };
  struct Mesh {
    Side side;
    std::vector<Plane> planes;
  };

  EmbreeDevice device_;
  RTCScene scene_;
  std::vector<Mesh> meshes_;
};

}  // namespace fieldray
