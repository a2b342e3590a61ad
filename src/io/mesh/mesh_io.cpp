#include "fieldray/io/mesh/mesh_io.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "fieldray/io/formats.h"
#include "fieldray/io/mesh/mesh_ply.h"
#include "fieldray/io/readers_module.h"
#include "fieldray/util/error.h"

namespace fieldray {

TriangleMesh loadTriangleMesh(const std::string& file, const std::string& jsonPath) {
  if (!std::filesystem::is_regular_file(file))
    throw InputError(file, jsonPath, "cannot open mesh file");
  if (lowerExtension(file) == ".ply" || isPlyFile(file)) return loadPlyMesh(file, jsonPath);
  TriangleMesh mesh;
  throwIfFailed(readersModule().readAssimpMesh(file, jsonPath, mesh));
  return mesh;
}

MeshReport checkClosedMesh(TriangleMesh& mesh, const std::string& file,
                           const std::string& jsonPath) {
  MeshReport report;
  // Weld: formats like STL and OBJ-with-UV-seams repeat a position once per face or per seam.
  std::map<std::array<double, 3>, std::uint32_t> firstAt;
  std::vector<std::uint32_t> remap(mesh.vertices.size());
  std::vector<Vec3d> welded;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3d& v = mesh.vertices[i];
    if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z()))
      throw InputError(file, jsonPath, "vertex " + std::to_string(i) + " is not finite");
    auto [it, inserted] = firstAt.try_emplace({v.x(), v.y(), v.z()}, std::uint32_t(welded.size()));
    if (inserted) welded.push_back(v);
    remap[i] = it->second;
  }
  report.weldedVertices = mesh.vertices.size() - welded.size();
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (const auto& t : mesh.triangles) {
    if (t[0] >= remap.size() || t[1] >= remap.size() || t[2] >= remap.size())
      throw InputError(file, jsonPath, "triangle refers to a vertex that does not exist");
    const std::array<std::uint32_t, 3> w{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      ++report.droppedDegenerate;
      continue;
    }
    triangles.push_back(w);
  }
  mesh.vertices = std::move(welded);
  mesh.triangles = std::move(triangles);
  if (mesh.triangles.empty())
    throw InputError(file, jsonPath, "mesh has no non-degenerate triangle");

  // Closed: every undirected edge used by exactly two triangles. Consistent: they traverse it
  // in opposite directions, so each directed edge occurs once.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) ++directed[(std::uint64_t(t[e]) << 32) | t[(e + 1) % 3]];
  std::size_t open = 0, inconsistent = 0;
  for (const auto& [key, count] : directed) {
    const std::uint64_t a = key >> 32, b = key & 0xffffffffu;
    const auto reverse = directed.find((b << 32) | a);
    const int back = reverse == directed.end() ? 0 : reverse->second;
    if (a > b && reverse != directed.end()) continue;  // count each undirected edge once
    if (count + back != 2)
      ++open;
    else if (count != 1)
      ++inconsistent;
  }
  if (open)
    throw InputError(file, jsonPath,
                     "mesh is not closed: " + std::to_string(open) +
                         " open edges (each edge must be shared by exactly two triangles)");
  if (inconsistent)
    throw InputError(file, jsonPath,
                     "mesh is not consistently oriented: " + std::to_string(inconsistent) +
                         " edges are traversed the same way by both of their triangles");

  double volume = 0;  // divergence theorem: Σ v0 · (v1 × v2) / 6
  for (const auto& t : mesh.triangles)
    volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6;
  if (volume == 0 || !std::isfinite(volume))
    throw InputError(file, jsonPath, "mesh encloses no volume");
  if (volume < 0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    report.flipped = true;
    volume = -volume;
  }
  report.volume = volume;
  return report;
}

}  // namespace fieldray
