// The math and ray types every stage shares, and nothing else: no JSON, no Embree, so the
// integrator, the fields and their tests compile without either (docs/design.md, "Layering").
// Vectors, matrices and rays are OpenVDB's; the rest is plain data.
#pragma once

#include <openvdb/math/Ray.h>
#include <openvdb/math/Vec3.h>

#include <array>
#include <cstdint>
#include <vector>

namespace fieldray {

using Vec3d = openvdb::math::Vec3d;
/// A ray of the fitted world: r(t) = eye + t·dir, |dir| = 1, t a world distance.
using WorldRay = openvdb::math::Ray<double>;

/// A numeric interval [lo, hi] (values, properties, percentiles).
struct ValueRange {
  double lo = 0, hi = 1;
};

/// An interval [t0, t1] of a ray.
struct RayInterval {
  double t0, t1;
  /// The triangle of mesh 0 (the extent) the interval starts on when it starts by entering
  /// it, else −1: a tet mesh starts its walk there without a point location.
  std::int32_t entryPrim = -1;
};

/// A closed, outward-oriented triangle mesh.
struct TriangleMesh {
  std::vector<Vec3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// The 12-triangle, outward-facing surface of an axis-aligned box.
TriangleMesh boxMesh(const Vec3d& lo, const Vec3d& hi);

/// The axis-aligned bounding box of points (lo > hi when there are none).
void pointBounds(const std::vector<Vec3d>& points, Vec3d& lo, Vec3d& hi);
/// The axis-aligned bounding box of a mesh's vertices.
void meshBounds(const TriangleMesh& mesh, Vec3d& lo, Vec3d& hi);

/// A cut-away plane: removes the half-space {x : (x − point)·normal > 0}.
struct ClipPlane {
  Vec3d point, normal;
};

/// True when the point survives every clip plane.
bool unclipped(const std::vector<ClipPlane>& clips, const Vec3d& point);

/// Keeps {t : (r(t) − point)·normal <= 0} of every interval, for every plane.
void clipIntervals(const std::vector<ClipPlane>& clips, const WorldRay& ray,
                   std::vector<RayInterval>& intervals);

}  // namespace fieldray
