// The Embree scene of every closed surface that bounds the integration set S (DESIGN §1):
// the image extent (a box, mesh 0) and, later, bounding meshes. One traversal per ray
// collects every crossing through an intersection-context filter that records and rejects
// each hit; the crossings are refined in double precision against their triangle's plane,
// sorted, de-duplicated (Embree reports a ray through a shared edge or vertex once per
// triangle), classified entry/exit by the sign of d·n, and swept with a depth count per mesh,
// so a ray that starts inside a mesh is right.
#pragma once

#include <embree3/rtcore.h>

#include <array>
#include <cstdint>
#include <vector>

#include "fieldray/camera.h"

namespace fieldray {

/// A closed, outward-oriented triangle mesh in the fitted world.
struct TriangleMesh {
  std::vector<Vec3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// The 12-triangle, outward-facing surface of an axis-aligned box.
TriangleMesh boxMesh(const Vec3d& lo, const Vec3d& hi);

/// An interval [t0, t1] of a ray.
struct RayInterval {
  double t0, t1;
  /// The triangle of mesh 0 (the extent) the interval starts on when it starts by entering
  /// it, else −1: a tet mesh starts its walk there without a point location.
  std::int32_t entryPrim = -1;
};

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
  /// Adds a cut-away plane: S loses the half-space {x : (x − point)·normal > 0}.
  void addClipPlane(const Vec3d& point, const Vec3d& normal);
  void commit();

  /// Replaces `out` by the intervals of `ray` (t >= 0) inside S, front to back. Afterwards
  /// scratch.crossings holds every surface crossing of the ray (t >= 0), sorted.
  void intervals(const WorldRay& ray, BoundaryScratch& scratch,
                 std::vector<RayInterval>& out) const;

  /// True when the point survives every clip plane.
  bool unclipped(const Vec3d& point) const;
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

  struct ClipPlane {
    Vec3d point, normal;
  };

  EmbreeDevice device_;
  RTCScene scene_;
  std::vector<Mesh> meshes_;
  std::vector<ClipPlane> clips_;
};

}  // namespace fieldray
