#include "fieldray/field/tet_mesh_field.h"

#include <algorithm>
#include <cmath>

#include "fieldray/util/error.h"

namespace fieldray {
namespace {

ValueRange nodeValueRange(const TetMesh& mesh) {
  if (mesh.values.empty()) return {0, 0};
  const auto [mn, mx] = std::minmax_element(mesh.values.begin(), mesh.values.end());
  return {*mn, *mx};
}

/// The outward faces of a positively oriented tet; face i is opposite node i.
constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

}  // namespace

namespace {

/// A tet's face by its sorted node triple; sorting them brings the tets that share it together.
struct Face {
  std::array<std::int32_t, 3> key;
  std::uint32_t tet;
  std::int8_t face;
};

std::vector<Face> sortedFaces(const TetMesh& mesh) {
  std::vector<Face> faces;
  faces.reserve(4 * mesh.tets.size());
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      std::array<std::int32_t, 3> key = {mesh.tets[t][kFaces[i][0]], mesh.tets[t][kFaces[i][1]],
                                         mesh.tets[t][kFaces[i][2]]};
      std::sort(key.begin(), key.end());
      faces.push_back({key, std::uint32_t(t), std::int8_t(i)});
    }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.key != b.key ? a.key < b.key : a.tet < b.tet;
  });
  return faces;
}

/// Drops the tets that repeat another's four nodes, and of the tets that share a face more
/// than two ways (overlapping tets, which a real ElmerSolver mesh has) keeps the first on
/// each side of the face; counts both into mesh.repairs. Repeats until every face is shared
/// by at most two tets (dropping one overlap never makes another). Returns the sorted faces of
/// the tets kept, which the adjacency is built from.
std::vector<Face> dropOverlappingTets(TetMesh& mesh, const std::string& file,
                                      const std::string& jsonPath) {
  std::size_t duplicates = 0, overlapping = 0, overShared = 0;
  {
    std::vector<std::pair<std::array<std::int32_t, 4>, std::uint32_t>> sorted;
    sorted.reserve(mesh.tets.size());
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      auto key = mesh.tets[t];
      std::sort(key.begin(), key.end());
      sorted.push_back({key, std::uint32_t(t)});
    }
    std::sort(sorted.begin(), sorted.end());
    std::vector<bool> drop(mesh.tets.size(), false);
    for (std::size_t i = 1; i < sorted.size(); ++i)
      if (sorted[i].first == sorted[i - 1].first) drop[sorted[i].second] = true, ++duplicates;
    if (duplicates) {
      std::size_t kept = 0;
      for (std::size_t t = 0; t < mesh.tets.size(); ++t)
        if (!drop[t]) mesh.tets[kept++] = mesh.tets[t];
      mesh.tets.resize(kept);
    }
  }
  std::vector<Face> faces;
  for (int pass = 0;; ++pass) {
    faces = sortedFaces(mesh);
    std::vector<bool> drop(mesh.tets.size(), false);
    bool any = false;
    for (std::size_t i = 0; i < faces.size();) {
      std::size_t j = i + 1;
      while (j < faces.size() && faces[j].key == faces[i].key) ++j;
      if (j - i > 2) {
        ++overShared;
        // The side of the face each tet lies on: the sign of its fourth node's volume.
        const Vec3d &a = mesh.nodes[faces[i].key[0]], &b = mesh.nodes[faces[i].key[1]],
                    &c = mesh.nodes[faces[i].key[2]];
        bool keptAbove = false, keptBelow = false;
        for (std::size_t k = i; k < j; ++k) {
          if (drop[faces[k].tet]) continue;
          const Vec3d& d = mesh.nodes[mesh.tets[faces[k].tet][faces[k].face]];
          const bool above = (b - a).cross(c - a).dot(d - a) > 0;
          bool& kept = above ? keptAbove : keptBelow;
          if (kept) {
            drop[faces[k].tet] = true;
            any = true;
          }
          kept = true;
        }
      }
      i = j;
    }
    if (!any) break;
    if (pass > 8)
      throw InputError(file, jsonPath + ".file",
                       "tets overlap in ways that dropping the extras does not resolve");
    std::size_t kept = 0;
    for (std::size_t t = 0; t < mesh.tets.size(); ++t)
      if (!drop[t]) mesh.tets[kept++] = mesh.tets[t];
    overlapping += mesh.tets.size() - kept;
    mesh.tets.resize(kept);
  }
  if (mesh.tets.empty()) throw InputError(file, jsonPath + ".file", "the mesh has no valid tets");
  if (duplicates)
    mesh.repairs.push_back(std::to_string(duplicates) +
                           " duplicate tets (the same four nodes) "
                           "dropped");
  if (overlapping)
    mesh.repairs.push_back(std::to_string(overShared) + " faces shared by more than two tets: " +
                           std::to_string(overlapping) + " overlapping tets dropped");
  return faces;
}

}  // namespace

TetMeshField TetMeshField::fromMesh(TetMesh mesh, const std::string& file,
                                    const std::string& jsonPath) {
  const std::vector<Face> faces = dropOverlappingTets(mesh, file, jsonPath);
  TetMeshField f;
  const std::size_t n = mesh.tets.size();
  f.tets.resize(n);
  // Face adjacency from the sorted faces (at most two tets a face now).
  for (auto& tet : f.tets)
    for (int i = 0; i < 4; ++i) tet.neighbor[i] = tet.neighborFace[i] = -1;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i == 2) {
      const Face &a = faces[i], &b = faces[i + 1];
      f.tets[a.tet].neighbor[a.face] = std::int32_t(b.tet);
      f.tets[a.tet].neighborFace[a.face] = b.face;
      f.tets[b.tet].neighbor[b.face] = std::int32_t(a.tet);
      f.tets[b.tet].neighborFace[b.face] = a.face;
    } else {
      const auto& tet = mesh.tets[faces[i].tet];
      const int* v = kFaces[faces[i].face];
      f.boundaryFaces.push_back({tet[v[0]], tet[v[1]], tet[v[2]]});
      f.boundaryTet.push_back(std::int32_t(faces[i].tet));
      f.boundaryTetFace.push_back(faces[i].face);
    }
    i = j;
  }
  f.mesh = std::move(mesh);
  f.valueRange = nodeValueRange(f.mesh);
  return f;
}

void TetMeshField::finalize(const Affine& fittedFromWorld) {
  for (Vec3d& p : mesh.nodes) p = fittedFromWorld.apply(p);
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const auto& ids = mesh.tets[t];
    const Vec3d p[4] = {mesh.nodes[ids[0]], mesh.nodes[ids[1]], mesh.nodes[ids[2]],
                        mesh.nodes[ids[3]]};
    Tet& k = tets[t];
    for (int i = 0; i < 4; ++i) {
      const Vec3d &a = p[kFaces[i][0]], &b = p[kFaces[i][1]], &c = p[kFaces[i][2]];
      k.normal[i] = (b - a).cross(c - a);
      k.offset[i] = k.normal[i].dot(a);
    }
    // ∇v from the edge vectors: g = Σ Δv_i (e_j × e_k) / (e1 · (e2 × e3)).
    const Vec3d e1 = p[1] - p[0], e2 = p[2] - p[0], e3 = p[3] - p[0];
    const double v0 = mesh.values[ids[0]];
    const double dv1 = mesh.values[ids[1]] - v0, dv2 = mesh.values[ids[2]] - v0,
                 dv3 = mesh.values[ids[3]] - v0;
    const double det = e1.dot(e2.cross(e3));
    k.gradient = (e2.cross(e3) * dv1 + e3.cross(e1) * dv2 + e1.cross(e2) * dv3) / det;
    k.constant = v0 - k.gradient.dot(p[0]);
  }
  buildLocator();
}

TriangleMesh TetMeshField::extentMesh() const {
  TriangleMesh out;
  out.vertices = mesh.nodes;
  out.triangles.reserve(boundaryFaces.size());
  for (const auto& f : boundaryFaces)
    out.triangles.push_back({std::uint32_t(f[0]), std::uint32_t(f[1]), std::uint32_t(f[2])});
  return out;
}

void TetMeshField::nodeBounds(Vec3d& lo, Vec3d& hi) const { pointBounds(mesh.nodes, lo, hi); }

void TetMeshField::buildLocator() {
  Vec3d lo, hi;
  nodeBounds(lo, hi);
  const Vec3d size = hi - lo;
  // Cells about half a mean tet across, so a cell lists few tets (measured on the bracket:
  // coarser cells make point location the walk's largest cost).
  const double volume =
      std::max(size.x(), 1e-12) * std::max(size.y(), 1e-12) * std::max(size.z(), 1e-12);
  const double cell = std::cbrt(volume / (8.0 * double(std::max<std::size_t>(tets.size(), 1))));
  for (int a = 0; a < 3; ++a) {
    gridRes_[a] = std::clamp(int(std::ceil(size[a] / cell)), 1, 256);
    gridCell_[a] = std::max(size[a], 1e-12) / gridRes_[a];
  }
  gridMin_ = lo;
  const std::size_t cells = std::size_t(gridRes_[0]) * gridRes_[1] * gridRes_[2];
  auto cellRange = [&](std::size_t t, int lo3[3], int hi3[3]) {
    Vec3d a(HUGE_VAL, HUGE_VAL, HUGE_VAL), b = -a;
    for (std::int32_t id : mesh.tets[t])
      for (int k = 0; k < 3; ++k) {
        a[k] = std::min(a[k], mesh.nodes[id][k]);
        b[k] = std::max(b[k], mesh.nodes[id][k]);
      }
    for (int k = 0; k < 3; ++k) {
      const double pad = 1e-9 * (1 + std::abs(a[k]) + std::abs(b[k]));
      lo3[k] = std::clamp(int(std::floor((a[k] - pad - gridMin_[k]) / gridCell_[k])), 0,
                          gridRes_[k] - 1);
      hi3[k] = std::clamp(int(std::floor((b[k] + pad - gridMin_[k]) / gridCell_[k])), 0,
                          gridRes_[k] - 1);
    }
  };
  cellStart_.assign(cells + 1, 0);
  int a[3], b[3];
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
      cellTets_.resize(cellStart_[cells]);
      fill.assign(cellStart_.begin(), cellStart_.end() - 1);
    }
    for (std::size_t t = 0; t < tets.size(); ++t) {
      cellRange(t, a, b);
      for (int z = a[2]; z <= b[2]; ++z)
        for (int y = a[1]; y <= b[1]; ++y)
          for (int x = a[0]; x <= b[0]; ++x) {
            const std::size_t c = (std::size_t(z) * gridRes_[1] + y) * gridRes_[0] + x;
            if (pass == 0)
              ++cellStart_[c + 1];
            else
              cellTets_[fill[c]++] = std::uint32_t(t);
          }
    }
  }
}

template <class Fn>
void TetMeshField::forCandidates(const Vec3d& x, Fn&& fn) const {
  int c[3];
  for (int k = 0; k < 3; ++k) {
    const double u = (x[k] - gridMin_[k]) / gridCell_[k];
    if (!(u > -1e-6 && u < gridRes_[k] + 1e-6)) return;  // outside the bounds (or NaN)
    c[k] = std::clamp(int(std::floor(u)), 0, gridRes_[k] - 1);
  }
  const std::size_t cell = (std::size_t(c[2]) * gridRes_[1] + c[1]) * gridRes_[0] + c[0];
  for (std::uint32_t i = cellStart_[cell]; i < cellStart_[cell + 1]; ++i)
    fn(std::int32_t(cellTets_[i]));
}

bool TetMeshField::locateForward(const Vec3d& o, const Vec3d& d, double t, std::int32_t& tet,
                                 double& exitT, int& exitFace) const {
  const double eps = 1e-9 * (1 + std::abs(t));
  double best = t + eps;
  tet = -1;
  const Vec3d x = o + d * t;
  forCandidates(x, [&](std::int32_t k) {
    const Tet& c = tets[k];
    // Cheap rejection first: x must lie in the tet (to a tolerance) before any division.
    for (int i = 0; i < 4; ++i)
      if (c.offset[i] - c.normal[i].dot(x) < -1e-7 * c.normal[i].length() * (1 + std::abs(t)))
        return;
    double tIn = -std::numeric_limits<double>::infinity(),
           tOut = std::numeric_limits<double>::infinity();
    int face = -1;
    for (int i = 0; i < 4; ++i) {
      const double nd = c.normal[i].dot(d), num = c.offset[i] - c.normal[i].dot(o);
      if (nd > 0) {
        if (num / nd < tOut) {
          tOut = num / nd;
          face = i;
        }
      } else if (nd < 0) {
        tIn = std::max(tIn, num / nd);
      } else if (num < 0) {
        return;  // parallel to the face, outside it
      }
    }
    if (tIn <= t + eps && tOut > best) {
      best = tOut;
      tet = k;
      exitT = tOut;
      exitFace = face;
    }
  });
  return tet >= 0;
}

std::int32_t TetMeshField::locatePoint(const Vec3d& x) const {
  // The tet whose worst face distance (relative to the face's size) is best.
  std::int32_t found = -1;
  double bestWorst = -1e-9;
  forCandidates(x, [&](std::int32_t k) {
    const Tet& c = tets[k];
    double worst = 1e300;
    for (int i = 0; i < 4; ++i) {
      const double len = c.normal[i].length();
      worst = std::min(worst, len > 0 ? (c.offset[i] - c.normal[i].dot(x)) / len : 0);
    }
    if (worst > bestWorst) {
      bestWorst = worst;
      found = k;
    }
  });
  return found;
}

}  // namespace fieldray
