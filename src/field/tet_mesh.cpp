// Tetrahedralisation of finite-element cells (see tet_mesh.h for the rules).
#include "fieldray/field/tet_mesh.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "fieldray/util/error.h"

namespace fieldray {
namespace {

/// The linear cell a VTK type is rendered as, by its corner nodes (which come first).
enum class Shape { Skip, Tet, Hex, Voxel, Wedge, Pyramid, Unsupported };

Shape shapeOf(int vtkType, int& corners, bool& quadratic) {
  quadratic = false;
  switch (vtkType) {
    case 10:
      corners = 4;
      return Shape::Tet;
    case 24:
      corners = 4;
      quadratic = true;
      return Shape::Tet;
    case 11:
      corners = 8;
      return Shape::Voxel;
    case 12:
      corners = 8;
      return Shape::Hex;
    case 25:
    case 29:
    case 33:
      corners = 8;
      quadratic = true;
      return Shape::Hex;
    case 13:
      corners = 6;
      return Shape::Wedge;
    case 26:
    case 31:
    case 32:
      corners = 6;
      quadratic = true;
      return Shape::Wedge;
    case 14:
      corners = 5;
      return Shape::Pyramid;
    case 27:
      corners = 5;
      quadratic = true;
      return Shape::Pyramid;
    // Vertices, lines, polygons and their quadratic forms: no volume.
    case 1:
    case 2:
    case 3:
    case 4:
    case 5:
    case 6:
    case 7:
    case 8:
    case 9:
    case 21:
    case 22:
    case 23:
    case 28:
    case 30:
    case 34:
    case 35:
      corners = 0;
      return Shape::Skip;
    default:
      corners = 0;
      return Shape::Unsupported;
  }
}

double signedVolume6(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
  return (b - a).cross(c - a).dot(d - a);
}

double longestEdge(const Vec3d p[4]) {
  double l = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) l = std::max(l, (p[i] - p[j]).length());
  return l;
}

/// Below this |6V| / L³ a tet is degenerate (a regular tet has 0.118).
constexpr double kDegenerate = 1e-10;

class Tetrahedraliser {
 public:
  Tetrahedraliser(UnstructuredCells& cells, std::vector<double>& values, const std::string& file,
                  const std::string& jsonPath)
      : cells_(cells), values_(values), file_(file), path_(jsonPath) {}

  std::vector<std::array<std::int32_t, 4>> tets;
  std::size_t droppedDegenerate = 0;
  std::size_t droppedDegenerateInput = 0, reorientedInput = 0;

  /// An input tet: kept as it is; an inverted one (negative volume in VTK's node order) is
  /// turned the right way, which leaves its linear field unchanged, and a degenerate one
  /// (zero volume, no interior to render) is dropped; both are counted for the warning, as
  /// ParaView draws such meshes too.
  void inputTet(std::size_t, const std::int64_t* n) {
    Vec3d p[4];
    for (int i = 0; i < 4; ++i) p[i] = cells_.points[n[i]];
    const double v6 = signedVolume6(p[0], p[1], p[2], p[3]), l = longestEdge(p);
    if (!(std::abs(v6) > kDegenerate * l * l * l)) {
      ++droppedDegenerateInput;
      return;
    }
    const bool inverted = v6 < 0;
    reorientedInput += inverted;
    tets.push_back({std::int32_t(n[0]), std::int32_t(n[inverted ? 2 : 1]),
                    std::int32_t(n[inverted ? 1 : 2]), std::int32_t(n[3])});
  }

  /// A generated tet: oriented by the sign of its volume; degenerate ones (collapsed cells)
  /// dropped.
  void generatedTet(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
    const Vec3d p[4] = {cells_.points[a], cells_.points[b], cells_.points[c], cells_.points[d]};
    const double v6 = signedVolume6(p[0], p[1], p[2], p[3]), l = longestEdge(p);
    if (!(std::abs(v6) > kDegenerate * l * l * l)) {
      ++droppedDegenerate;
      return;
    }
    if (v6 < 0) std::swap(c, d);
    tets.push_back({std::int32_t(a), std::int32_t(b), std::int32_t(c), std::int32_t(d)});
  }

  /// Fan from a centre node over faces given as corner lists (3 or 4 corners).
  void fan(const std::int64_t* corners, int count, const std::vector<std::vector<int>>& faces) {
    Vec3d centre(0, 0, 0);
    double value = 0;
    for (int i = 0; i < count; ++i) {
      centre += cells_.points[corners[i]];
      value += values_[corners[i]];
    }
    const auto c = std::int64_t(cells_.points.size());
    cells_.points.push_back(centre / count);
    values_.push_back(value / count);
    for (const auto& f : faces) {
      if (f.size() == 3) {
        generatedTet(c, corners[f[0]], corners[f[1]], corners[f[2]]);
      } else {
        std::int64_t t[2][3];
        splitQuad(corners[f[0]], corners[f[1]], corners[f[2]], corners[f[3]], t);
        for (auto& tri : t) generatedTet(c, tri[0], tri[1], tri[2]);
      }
    }
  }

  /// The two triangles of quad (a, b, c, d) along the diagonal through its lowest node number,
  /// which both cells sharing the quad choose alike.
  static void splitQuad(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d,
                        std::int64_t out[2][3]) {
    const std::int64_t lowest = std::min({a, b, c, d});
    if (lowest == a || lowest == c) {
      std::int64_t t[2][3] = {{a, b, c}, {a, c, d}};
      std::copy(&t[0][0], &t[0][0] + 6, &out[0][0]);
    } else {
      std::int64_t t[2][3] = {{a, b, d}, {b, c, d}};
      std::copy(&t[0][0], &t[0][0] + 6, &out[0][0]);
    }
  }

 private:
  UnstructuredCells& cells_;
  std::vector<double>& values_;
  const std::string& file_;
  const std::string& path_;
};

const std::vector<std::vector<int>> kHexFaces = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                 {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
const std::vector<std::vector<int>> kWedgeFaces = {
    {0, 1, 2}, {3, 5, 4}, {0, 3, 4, 1}, {1, 4, 5, 2}, {2, 5, 3, 0}};

}  // namespace

TetMesh toTetMesh(UnstructuredCells cells, const std::string& array, const std::string& file,
                  const std::string& jsonPath) {
  auto fail = [&](const std::string& why) -> InputError { return InputError(file, jsonPath, why); };
  // The array's own errors name the block's "array" key (field.array, field.attributes.T.array).
  const std::string suffix = ".file";
  const std::string arrayPath =
      jsonPath.size() > suffix.size() &&
              jsonPath.compare(jsonPath.size() - suffix.size(), suffix.size(), suffix) == 0
          ? jsonPath.substr(0, jsonPath.size() - suffix.size()) + ".array"
          : jsonPath;
  auto failArray = [&](const std::string& why) -> InputError {
    return InputError(file, arrayPath, why);
  };
  const std::size_t nPoints = cells.points.size(), nCells = cells.cellCount();
  if (cells.offsets.size() != nCells + 1)
    throw fail("cell offsets and cell types disagree in count");
  // Node numbers are 32-bit in the walk; hexahedra and wedges add a centre node each.
  if (double(nPoints) + double(nCells) > 2e9) throw fail("more than 2·10⁹ points and cells");
  for (const Vec3d& p : cells.points)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw fail("a point has a non-finite coordinate");

  // The scalar: by name, else the first point array, else the first cell array.
  const UnstructuredCells::Array* chosen = nullptr;
  for (int pass = 0; pass < 2 && !chosen; ++pass)
    for (const auto& a : cells.arrays)
      if (array.empty() ? a.perCell == (pass == 1) : a.name == array) {
        chosen = &a;
        break;
      }
  if (!chosen) {
    std::string names;
    for (const auto& a : cells.arrays)
      names += (names.empty() ? "" : ", ") + ("\"" + a.name + "\"");
    throw failArray(array.empty() ? "the mesh has no scalar array"
                                  : "no array named \"" + array +
                                        "\" (arrays: " + (names.empty() ? "none" : names) + ")");
  }
  if (chosen->values.size() != (chosen->perCell ? nCells : nPoints))
    throw failArray("array \"" + chosen->name + "\" has " + std::to_string(chosen->values.size()) +
                    " values for " + std::to_string(chosen->perCell ? nCells : nPoints) +
                    (chosen->perCell ? " cells" : " points"));

  // Check every cell first; then cell data onto the nodes (mean over the cells using a node).
  std::size_t skipped = 0, quadratic = 0, split = 0;
  for (std::size_t c = 0; c < nCells; ++c) {
    int corners;
    bool quad;
    const Shape shape = shapeOf(cells.types[c], corners, quad);
    if (shape == Shape::Unsupported)
      throw fail("cell " + std::to_string(c) + " has unsupported VTK cell type " +
                 std::to_string(cells.types[c]));
    if (shape == Shape::Skip) continue;
    const std::int64_t b = cells.offsets[c], e = cells.offsets[c + 1];
    if (b < 0 || e < b || e > std::int64_t(cells.connectivity.size()))
      throw fail("cell " + std::to_string(c) + " has offsets outside the connectivity list");
    if (e - b < corners)
      throw fail("cell " + std::to_string(c) + " of type " + std::to_string(cells.types[c]) +
                 " has " + std::to_string(e - b) + " nodes");
    for (std::int64_t i = b; i < e; ++i)
      if (cells.connectivity[i] < 0 || cells.connectivity[i] >= std::int64_t(nPoints))
        throw fail("cell " + std::to_string(c) + " uses node " +
                   std::to_string(cells.connectivity[i]) + ", out of range [0, " +
                   std::to_string(nPoints) + ")");
  }
  std::vector<double> values;
  if (chosen->perCell) {
    values.assign(nPoints, 0);
    std::vector<int> uses(nPoints, 0);
    for (std::size_t c = 0; c < nCells; ++c) {
      int corners;
      bool quad;
      if (shapeOf(cells.types[c], corners, quad) == Shape::Skip) continue;
      for (int i = 0; i < corners; ++i) {
        const auto n = cells.connectivity[cells.offsets[c] + i];
        values[n] += chosen->values[c];
        ++uses[n];
      }
    }
    for (std::size_t n = 0; n < nPoints; ++n)
      if (uses[n]) values[n] /= uses[n];
  } else {
    values = chosen->values;
  }

  Tetrahedraliser t(cells, values, file, jsonPath);
  for (std::size_t c = 0; c < nCells; ++c) {
    int corners;
    bool quad;
    const Shape shape = shapeOf(cells.types[c], corners, quad);
    if (shape == Shape::Skip) {
      ++skipped;
      continue;
    }
    quadratic += quad;
    const std::int64_t* n = &cells.connectivity[cells.offsets[c]];
    switch (shape) {
      case Shape::Tet:
        t.inputTet(c, n);
        break;
      case Shape::Hex:
        t.fan(n, 8, kHexFaces);
        ++split;
        break;
      case Shape::Voxel: {
        const std::int64_t hex[8] = {n[0], n[1], n[3], n[2], n[4], n[5], n[7], n[6]};
        t.fan(hex, 8, kHexFaces);
        ++split;
        break;
      }
      case Shape::Wedge:
        t.fan(n, 6, kWedgeFaces);
        ++split;
        break;
      case Shape::Pyramid: {
        std::int64_t tri[2][3];
        Tetrahedraliser::splitQuad(n[0], n[1], n[2], n[3], tri);
        for (auto& f : tri) t.generatedTet(f[0], f[1], f[2], n[4]);
        ++split;
        break;
      }
      default:
        break;
    }
  }
  if (t.tets.empty()) throw fail("the mesh has no volume cells");

  // Keep only the nodes the tets use (quadratic mid-edge nodes go).
  TetMesh mesh;
  std::vector<std::int32_t> remap(cells.points.size(), -1);
  for (auto& tet : t.tets)
    for (auto& n : tet) {
      if (remap[n] < 0) {
        if (!std::isfinite(values[n]))
          throw fail("array \"" + chosen->name + "\" has no finite value at node " +
                     std::to_string(n) + ", which a tet uses");
        remap[n] = std::int32_t(mesh.nodes.size());
        mesh.nodes.push_back(cells.points[n]);
        mesh.values.push_back(values[n]);
      }
      n = remap[n];
    }
  mesh.tets = std::move(t.tets);
  mesh.arrayName = chosen->name;
  mesh.arrayWasPerCell = chosen->perCell;
  if (quadratic)
    mesh.notes.push_back(std::to_string(quadratic) +
                         " quadratic cells rendered by their corner nodes");
  if (split)
    mesh.notes.push_back(std::to_string(split) + " hexahedra, wedges and pyramids split into tets");
  if (t.droppedDegenerate)
    mesh.notes.push_back(std::to_string(t.droppedDegenerate) +
                         " degenerate tets of collapsed cells dropped");
  if (t.droppedDegenerateInput)
    mesh.repairs.push_back(std::to_string(t.droppedDegenerateInput) +
                           " degenerate tets (zero volume) dropped");
  if (t.reorientedInput)
    mesh.repairs.push_back(std::to_string(t.reorientedInput) +
                           " inverted tets (negative volume in VTK's node order) turned over");
  if (skipped)
    mesh.notes.push_back(std::to_string(skipped) +
                         " cells without volume (points, lines, faces) skipped");
  if (chosen->perCell)
    mesh.notes.push_back("cell array \"" + chosen->name + "\" averaged onto the nodes");
  return mesh;
}

}  // namespace fieldray
