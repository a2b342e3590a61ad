#include "fieldray/math/geometry.h"

#include <algorithm>
#include <cmath>

namespace fieldray {

TriangleMesh boxMesh(const Vec3d& lo, const Vec3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  // Counter-clockwise seen from outside, so (v1 − v0) × (v2 − v0) points out.
  const std::uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

void meshBounds(const TriangleMesh& mesh, Vec3d& lo, Vec3d& hi) {
  pointBounds(mesh.vertices, lo, hi);
}

void pointBounds(const std::vector<Vec3d>& points, Vec3d& lo, Vec3d& hi) {
  lo = Vec3d(HUGE_VAL, HUGE_VAL, HUGE_VAL);  // coordinates may exceed any finite sentinel
  hi = -lo;
  for (const Vec3d& v : points)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
}

bool unclipped(const std::vector<ClipPlane>& clips, const Vec3d& point) {
  for (const ClipPlane& c : clips)
    if ((point - c.point).dot(c.normal) > 0) return false;
  return true;
}

void clipIntervals(const std::vector<ClipPlane>& clips, const WorldRay& ray,
                   std::vector<RayInterval>& out) {
  const Vec3d& o = ray.eye();
  const Vec3d& d = ray.dir();
  // Clip planes keep {t : s0 + t·ds <= 0} of every interval.
  for (const ClipPlane& c : clips) {
    const double s0 = (o - c.point).dot(c.normal), ds = d.dot(c.normal);
    std::size_t n = 0;
    for (RayInterval iv : out) {
      if (ds == 0) {
        if (s0 > 0) continue;
      } else if (ds > 0) {
        iv.t1 = std::min(iv.t1, -s0 / ds);
      } else {
        if (-s0 / ds > iv.t0) {
          iv.t0 = -s0 / ds;
          iv.entryPrim = -1;
        }
      }
      if (iv.t1 > iv.t0) out[n++] = iv;
    }
    out.resize(n);
  }
}

}  // namespace fieldray
