// Polyhedra for the bounds tests, and writers for the mesh formats assimp reads.
#pragma once

#include <cmath>
#include <fstream>
#include <map>
#include <string>

#include "fieldray/trace/boundary_scene.h"

namespace fieldray::test {

/// A subdivided icosahedron with vertices on the sphere (centre, radius): a convex polyhedron.
inline TriangleMesh icosphere(const Vec3d& centre, double radius, int subdivisions) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3d> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                          {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                          {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& x : v) x.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      Vec3d m = v[a] + v[b];
      m.normalize();
      v.push_back(m);
      return mid[key] = std::uint32_t(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    for (const auto& t : f) {
      const auto a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      g.push_back({t[0], a, c});
      g.push_back({t[1], b, a});
      g.push_back({t[2], c, b});
      g.push_back({a, b, c});
    }
    f = g;
  }
  TriangleMesh mesh;
  for (const auto& x : v) mesh.vertices.push_back(centre + x * radius);
  mesh.triangles = f;
  return mesh;
}

/// Entry and exit of a ray through a convex polyhedron (every face plane clips the ray).
inline bool convexChord(const TriangleMesh& mesh, const Vec3d& o, const Vec3d& d, double& t0,
                        double& t1) {
  t0 = 0;
  t1 = 1e300;
  for (const auto& tri : mesh.triangles) {
    const Vec3d& a = mesh.vertices[tri[0]];
    const Vec3d n = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
    const double nd = n.dot(d), dist = n.dot(a - o);  // inside: n·(x − a) <= 0
    if (nd == 0) {
      if (dist < 0) return false;
      continue;
    }
    const double t = dist / nd;
    if (nd < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
  }
  return t1 > t0;
}

inline void writeObj(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  out.precision(17);
  for (const auto& v : m.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

inline void writePly(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  out.precision(17);
  out << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
      << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices) out << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

inline void writeStl(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  out.precision(9);
  out << "solid test\n";
  for (const auto& t : m.triangles) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3d& v = m.vertices[t[k]];
      out << "   vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid test\n";
}

}  // namespace fieldray::test
