// Finite-element meshes: exact rendering of linear fields on tets against closed
// forms, non-convex meshes, rays through vertices and edges, every reader on meshes the test
// writes, malformed files, and the real data in ../shared/data/fem.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <cmath>

#include "fem_util.h"
#include "fieldray/io/mesh/tet_mesh_files.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/camera.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"
#include "test_truth.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using test::FemMesh;
using test::TempDir;

// Dyadic gradient and spacing: every node value is exact in float32, so the mesh field is
// exactly linear and the properties match the closed forms to double rounding.
test::LinearField dyadicField() {
  test::LinearField f;
  f.g = Vec3d(0.25, 0.5, -0.125);
  f.v0 = 1;
  return f;
}

std::unique_ptr<Scene> buildMeshScene(const TempDir& dir, const std::string& file,
                                      const json& extra = json::object()) {
  json s = {{"field", {{"type", "mesh"}, {"file", file}}},
            {"fit", "none"},
            {"image", {{"width", 24}, {"height", 20}}},
            {"model", {{"tau", 1.5}, {"gamma", 2.0}}}};
  s.merge_patch(extra);
  return buildScene(parseScene(s, dir.file("scene.json")));
}

void expectProperties(const PropertySet& got, const PropertySet& want, const std::string& what) {
  EXPECT_NEAR(got.Lambda, want.Lambda, 1e-9 * (1 + want.Lambda)) << what;
  EXPECT_NEAR(got.A, want.A, 1e-9) << what;
  EXPECT_NEAR(got.I, want.I, 1e-9) << what;
  EXPECT_NEAR(got.C, want.C, 1e-9 * (1 + std::abs(want.C))) << what;
  EXPECT_NEAR(got.M, want.M, 1e-9) << what;
  EXPECT_NEAR(got.D, want.D, 1e-9 * (1 + want.D)) << what;
}

class LinearMeshTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // A 2 × 2 × 2 box of side 0.5 cubes: [0, 1]³, 48 Kuhn tets.
    mesh = test::kuhnMesh({2, 2, 2}, 0.5, Vec3d(0, 0, 0), field);
    test::writeText(dir.file("cube.vtk"), test::legacyVtk(mesh, false));
    lo = field(Vec3d(0, 0, 1));
    hi = field(Vec3d(1, 1, 0));
  }
  void expectTruth(const Scene& scene, const Vec3d& o, Vec3d d, const std::string& what) {
    d.normalize();
    double t0, t1;
    ASSERT_TRUE(test::chord(o, d, Vec3d(0, 0, 0), Vec3d(1, 1, 1), t0, t1)) << what;
    expectProperties(traceRay(scene, WorldRay(o, d)),
                     test::linearTruth(field, lo, hi, o, d, t0, t1, 1.5, 2.0), what);
  }

  TempDir dir;
  test::LinearField field = dyadicField();
  FemMesh mesh;
  double lo = 0, hi = 1;
};

TEST_F(LinearMeshTest, ExactOnAxisAndObliqueRays) {
  const auto s = buildMeshScene(dir, "cube.vtk");
  expectTruth(*s, Vec3d(0.3, 0.6, 5), Vec3d(0, 0, -1), "axis z");
  expectTruth(*s, Vec3d(-3, 0.35, 0.8), Vec3d(1, 0, 0), "axis x");
  expectTruth(*s, Vec3d(-1, -1.5, 3), Vec3d(0.8, 0.7, -1), "oblique");
  expectTruth(*s, Vec3d(3, 2.5, -2), Vec3d(-4.5, -3.6, 4), "oblique from behind");
  expectTruth(*s, Vec3d(0.4, 0.45, 0.55), Vec3d(0.3, -1, 0.2), "eye inside the mesh");
}

TEST_F(LinearMeshTest, RaysThroughVerticesAndEdgesKeepTheirLength) {
  const auto s = buildMeshScene(dir, "cube.vtk");
  // Along a lattice edge line (y = z = 0.5): through mesh vertices and along tet edges.
  expectTruth(*s, Vec3d(-2, 0.5, 0.5), Vec3d(1, 0, 0), "along edges");
  // The main diagonal: every cube's Kuhn diagonal, through the centre vertex.
  expectTruth(*s, Vec3d(-1, -1, -1), Vec3d(1, 1, 1), "main diagonal");
  // Through a face diagonal plane and the centre vertex from an odd direction.
  expectTruth(*s, Vec3d(0.5, 0.5, 3), Vec3d(0, 0, -1), "through the centre vertex");
  expectTruth(*s, Vec3d(-1, 0.5, -1), Vec3d(1, 0, 1), "through a face diagonal");
  // A constant field: Λ is the chord length exactly.
  const FemMesh ones =
      test::kuhnMesh({2, 2, 2}, 0.5, Vec3d(0, 0, 0), [](const Vec3d&) { return 1.0; });
  test::writeText(dir.file("ones.vtk"), test::legacyVtk(ones, true));
  const auto c = buildMeshScene(dir, "ones.vtk",
                                {{"field", {{"range", {0, 1}}}}, {"model", {{"gamma", 1.0}}}});
  const Vec3d dirs[] = {Vec3d(1, 0, 0), Vec3d(1, 1, 1), Vec3d(1, 1, 0), Vec3d(0, 1, 1)};
  for (Vec3d d : dirs) {
    d.normalize();
    const Vec3d o = Vec3d(0.5, 0.5, 0.5) - d * 3;
    double t0, t1;
    ASSERT_TRUE(test::chord(o, d, Vec3d(0, 0, 0), Vec3d(1, 1, 1), t0, t1));
    EXPECT_NEAR(traceRay(*c, WorldRay(o, d)).Lambda, t1 - t0, 1e-12) << d;
  }
}

TEST_F(LinearMeshTest, BothProjectionsThroughTheCamera) {
  for (const char* projection : {"perspective", "orthographic"}) {
    json cam = {{"projection", projection},
                {"eye", {2.5, 1.9, 3.1}},
                {"target", {0.5, 0.45, 0.5}},
                {"up", {0, 1, 0}}};
    if (std::string(projection) == "perspective")
      cam["fov"] = 40;
    else
      cam["height"] = 1.8;
    const auto s = buildMeshScene(dir, "cube.vtk", {{"camera", cam}});
    const PropertyImage img = renderProperties(*s);
    const Camera camera(s->view.camera, img.width, img.height);
    // Float image channels: 1e-6.
    const int checked =
        test::expectImageMatchesLinearTruth(img, camera, Vec3d(0, 0, 0), Vec3d(1, 1, 1), field, lo,
                                            hi, 1.5, 2.0, 1e-6, 1e-6, projection);
    EXPECT_GT(checked, 100) << projection;
  }
}

TEST_F(LinearMeshTest, FlawedMeshesRenderTheirValidPartExactlyWithAWarning) {
  // What real solver meshes hold (an ElmerSolver mesh has faces shared by three tets): an
  // inverted tet, a duplicate, a degenerate one, and an overlapping tet on an inner face.
  FemMesh flawed = mesh;
  std::swap(flawed.cells[5][1], flawed.cells[5][2]);  // inverted
  flawed.cells.push_back(flawed.cells[7]);            // duplicate
  flawed.types.push_back(10);
  flawed.cells.push_back({flawed.cells[0][0], flawed.cells[0][1], flawed.cells[0][2],
                          flawed.cells[0][2]});  // degenerate: a repeated node
  flawed.types.push_back(10);
  // An extra node just inside tet 9, beside its face opposite node 3: the face is then shared
  // by tet 9, its neighbour across it (or the boundary) and the new tet, which overlaps tet 9.
  const auto& t9 = flawed.cells[9];
  Vec3d inside(0, 0, 0);
  for (int i = 0; i < 4; ++i) inside += flawed.points[t9[i]] * (i == 3 ? 0.4 : 0.2);
  flawed.points.push_back(inside);
  flawed.values.push_back(field(inside));
  std::vector<std::int64_t> extra = {t9[0], t9[1], t9[2], std::int64_t(flawed.points.size() - 1)};
  if (test::volume6(flawed.points[extra[0]], flawed.points[extra[1]], flawed.points[extra[2]],
                    flawed.points[extra[3]]) < 0)
    std::swap(extra[1], extra[2]);
  flawed.cells.push_back(extra);
  flawed.types.push_back(10);
  test::writeText(dir.file("flawed.vtk"), test::legacyVtk(flawed, false));
  const auto scene = buildMeshScene(dir, "flawed.vtk");
  const auto& warnings = scene->data->warnings;
  std::string all;
  for (const std::string& w : warnings) all += w + "\n";
  for (const char* count : {"1 inverted tets", "1 duplicate tets", "1 degenerate tets",
                            "1 faces shared by more than two tets: 1 overlapping tets dropped"})
    EXPECT_NE(all.find(count), std::string::npos) << count << " not in:\n" << all;
  EXPECT_EQ(std::get<TetMeshField>(scene->data->field).tets.size(), mesh.cells.size());
  expectTruth(*scene, Vec3d(0.3, 0.45, -1), Vec3d(0.1, 0.05, 1), "axis-ish");
  expectTruth(*scene, Vec3d(-1, -0.7, -0.8), Vec3d(1.3, 1.1, 1), "oblique");
}

TEST_F(LinearMeshTest, HexahedraAndWedgesSplitIntoTheSameField) {
  // The same cube as 8 hexahedra, and as 16 wedges: the split (centre fan, min-index quad
  // diagonals) is conforming and the centre value is exact for a linear field.
  FemMesh hex;
  hex.points = mesh.points;
  hex.values = mesh.values;
  FemMesh wedge = hex;
  auto id = [](int i, int j, int k) { return std::int64_t((k * 3 + j) * 3 + i); };
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const std::int64_t c[8] = {
            id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
            id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        hex.cells.push_back(std::vector<std::int64_t>(c, c + 8));
        hex.types.push_back(12);
        wedge.cells.push_back({c[0], c[1], c[2], c[4], c[5], c[6]});
        wedge.cells.push_back({c[0], c[2], c[3], c[4], c[6], c[7]});
        wedge.types.insert(wedge.types.end(), {13, 13});
      }
  test::writeText(dir.file("hex.vtu"), test::vtu(hex, test::VtuMode::Base64));
  test::writeText(dir.file("wedge.msh"), test::gmsh(wedge, true));
  for (const char* file : {"hex.vtu", "wedge.msh"}) {
    const auto s = buildMeshScene(dir, file);
    expectTruth(*s, Vec3d(-1, -1.5, 3), Vec3d(0.8, 0.7, -1), file);
    expectTruth(*s, Vec3d(-1, -1, -1), Vec3d(1, 1, 1), std::string(file) + " diagonal");
    expectTruth(*s, Vec3d(0.25, 0.75, 4), Vec3d(0, 0, -1), std::string(file) + " axis");
  }
}

TEST_F(LinearMeshTest, PyramidsSplitIntoTheSameField) {
  // The unit cube as six pyramids on its faces with the apex at an added centre node.
  FemMesh pyr;
  for (int i = 0; i < 8; ++i) pyr.points.push_back(Vec3d(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  pyr.points.push_back(Vec3d(0.5, 0.5, 0.5));
  for (const Vec3d& p : pyr.points) pyr.values.push_back(field(p));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    pyr.cells.push_back({f[0], f[1], f[2], f[3], 8});
    pyr.types.push_back(14);
  }
  test::writeText(dir.file("pyr.vtk"), test::legacyVtk(pyr, true));
  const auto s = buildMeshScene(dir, "pyr.vtk");
  expectTruth(*s, Vec3d(-1, -1.5, 3), Vec3d(0.8, 0.7, -1), "pyramids");
  expectTruth(*s, Vec3d(0.5, 0.5, 3), Vec3d(0, 0, -1), "pyramids through the apex");
}

TEST_F(LinearMeshTest, ClipPlanesAndBoundsStillApply) {
  // S = mesh ∩ {x ≤ 0.5}: the walk starts by point location where the clip plane cuts in.
  const auto s = buildMeshScene(dir, "cube.vtk",
                                {{"clip", {{{"point", {0.5, 0, 0}}, {"normal", {1, 0, 0}}}}}});
  const Vec3d o(2, 0.3, 0.6), d(-1, 0, 0);
  const PropertySet got = traceRay(*s, WorldRay(o, d));
  expectProperties(got, test::linearTruth(field, lo, hi, o, d, 1.5, 2, 1.5, 2.0), "clipped");
}

TEST_F(LinearMeshTest, ThresholdAndSliceModesReadTheMeshExactly) {
  // The surface v = 1.1 of the linear field: a plane the threshold hit must lie on.
  json t = {{"mode", "threshold"},
            {"threshold", {{"value", 1.1}}},
            {"camera", {{"eye", {2.5, 1.9, 3.1}}, {"target", {0.5, 0.45, 0.5}}, {"fov", 40}}}};
  const auto ts = buildMeshScene(dir, "cube.vtk", t);
  const Film timg = renderFilm(*ts);
  const Camera camera(ts->view.camera, timg.width(), timg.height());
  int hits = 0;
  for (int y = 0; y < timg.height(); ++y)
    for (int x = 0; x < timg.width(); ++x) {
      const std::size_t i = std::size_t(y) * timg.width() + x;
      if (timg["A"][i] == 0) continue;
      ++hits;
      EXPECT_NEAR(field(camera.pixelRay(x, y)(timg["Z"][i])), 1.1, 1e-6) << x << "," << y;
      // The normal is the gradient's direction (facing the viewer).
      Vec3d g = field.g;
      g.normalize();
      EXPECT_NEAR(
          std::abs(timg["N.x"][i] * g.x() + timg["N.y"][i] * g.y() + timg["N.z"][i] * g.z()), 1,
          1e-5);
    }
  EXPECT_GT(hits, 15);
  json sl = {
      {"mode", "slice"}, {"slices", {{{"axis", "y"}, {"at", 0.3}}}}, {"camera", t["camera"]}};
  const auto ss = buildMeshScene(dir, "cube.vtk", sl);
  const Film simg = renderFilm(*ss);
  hits = 0;
  for (int y = 0; y < simg.height(); ++y)
    for (int x = 0; x < simg.width(); ++x) {
      const std::size_t i = std::size_t(y) * simg.width() + x;
      if (simg["slice.A"][i] == 0) continue;
      ++hits;
      const Vec3d p = camera.pixelRay(x, y)(simg["slice.Z"][i]);
      EXPECT_NEAR(p.y(), 0.3, 1e-6);
      EXPECT_NEAR(simg["slice.V"][i], field(p), 1e-6);
    }
  EXPECT_GT(hits, 15);
}

TEST(Mesh, NonConvexMeshIsCrossedInTwoIntervals) {
  // An L of three unit cubes: [0,2]×[0,1]×[0,1] plus [0,1]×[1,2]×[0,1].
  TempDir dir;
  const FemMesh l = test::kuhnMesh(
      {2, 2, 1}, 1, Vec3d(0, 0, 0), [](const Vec3d&) { return 1.0; },
      [](int i, int j, int) { return !(i == 1 && j == 1); });
  test::writeText(dir.file("l.vtk"), test::legacyVtk(l, false));
  const auto s =
      buildMeshScene(dir, "l.vtk", {{"field", {{"range", {0, 1}}}}, {"model", {{"gamma", 1.0}}}});
  // The line x + y = 2.5 at z = 0.5: upper arm for x in [0.5, 1], the notch, lower arm for
  // x in [1.5, 2]. It enters through a face diagonal of the top face (x = z).
  const Vec3d d = Vec3d(1, -1, 0) / std::sqrt(2.0);
  const Vec3d o2(0.5, 2.0, 0.5);
  const WorldRay ray(o2 - d * 1, d);
  const PropertySet p = traceRay(*s, ray);
  const double piece = 0.5 * std::sqrt(2.0);  // each arm's chord
  EXPECT_NEAR(p.Lambda, 2 * piece, 1e-12);
  // Centroid: the mean t of the two pieces [1, 1 + piece] and [1 + 2 piece, 1 + 3 piece].
  EXPECT_NEAR(p.C, 1 + 1.5 * piece, 1e-12);
  EXPECT_NEAR(p.D, 1, 1e-12);
  // Boundary crossings: two entries, two exits.
  BoundaryScratch scratch;
  std::vector<RayInterval> intervals;
  s->data->boundary->intervals(ray, s->view.clips, scratch, intervals);
  ASSERT_EQ(intervals.size(), 2u);
  EXPECT_NEAR(intervals[1].t0 - intervals[0].t1, piece, 1e-12);
}

TEST(Mesh, PhaseFunctionIsExactPerTet) {
  // Two regions of different gradient: j differs per tet, and I = Σ j_k (T_in − T_out)/τ.
  TempDir dir;
  const FemMesh m = test::kuhnMesh({2, 1, 1}, 1, Vec3d(0, 0, 0), [](const Vec3d& p) {
    return p.x() <= 1 ? 0.5 * p.x() : 0.5 + 0.25 * (p.x() - 1);
  });
  test::writeText(dir.file("m.vtk"), test::legacyVtk(m, false));
  const auto s = buildMeshScene(dir, "m.vtk",
                                {{"field", {{"range", {0, 1}}}},
                                 {"model", {{"gamma", 1.0}, {"tau", 2.0}, {"phase", "paper"}}},
                                 {"lights", {{{"direction", {1, 0, 0}}, {"weight", 1.0}}}}});
  const PropertySet p = traceRay(*s, WorldRay(Vec3d(-1, 0.3, 0.6), Vec3d(1, 0, 0)));
  // ρ = 0.5 x on [0,1] (j = 0.5), 0.5 + 0.25 (x − 1) on [1,2] (j = 0.25); t = x + 1.
  const double tau = 2, L1 = 0.25, L2 = 0.5 + 0.125;  // Λ over each half
  const double T1 = std::exp(-tau * L1), T2 = std::exp(-tau * (L1 + L2));
  EXPECT_NEAR(p.Lambda, L1 + L2, 1e-12);
  EXPECT_NEAR(p.I, (0.5 * (1 - T1) + 0.25 * (T1 - T2)) / tau, 1e-12);
}

TEST(Mesh, ClampedRangeSplitsSegmentsExactly) {
  // ρ = clamp(2x − 0.5): bends at x = 0.25 and 0.75 inside single tets.
  TempDir dir;
  const FemMesh m =
      test::kuhnMesh({1, 1, 1}, 1, Vec3d(0, 0, 0), [](const Vec3d& p) { return p.x(); });
  test::writeText(dir.file("m.vtk"), test::legacyVtk(m, false));
  const auto s = buildMeshScene(
      dir, "m.vtk", {{"field", {{"range", {0.25, 0.75}}}}, {"model", {{"gamma", 1.0}}}});
  const PropertySet p = traceRay(*s, WorldRay(Vec3d(-1, 0.3, 0.6), Vec3d(1, 0, 0)));
  EXPECT_NEAR(p.Lambda, 0.25 + 0.25, 1e-12);  // ramp 0→1 over 0.5 (area 0.25), then 1 over 0.25
  EXPECT_NEAR(p.M, 1, 1e-12);
  EXPECT_NEAR(p.D, 1.75, 1e-12);  // ρ reaches 1 at x = 0.75
}

FemMesh referenceMesh() {
  FemMesh m = test::kuhnMesh({2, 1, 1}, 0.5, Vec3d(1, 2, 3),
                             [](const Vec3d& p) { return p.x() * p.y() - p.z(); });
  return m;
}

void expectSameMesh(const TetMesh& got, const FemMesh& want, const std::string& what) {
  ASSERT_EQ(got.nodes.size(), want.points.size()) << what;
  ASSERT_EQ(got.tets.size(), want.cells.size()) << what;
  // Nodes are renumbered in order of first use; compare through the tets.
  for (std::size_t t = 0; t < got.tets.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      const auto g = got.tets[t][i];
      const auto w = want.cells[t][i];
      EXPECT_EQ(got.nodes[g], want.points[w]) << what;
      EXPECT_EQ(got.values[g], want.values[w]) << what;
    }
}

TEST(MeshReaders, EveryFormatRoundTripsAMeshTheTestWrote) {
  TempDir dir;
  const FemMesh m = referenceMesh();
  const std::vector<std::pair<std::string, std::string>> files = {
      {"a.vtk", test::legacyVtk(m, false)},
      {"b.vtk", test::legacyVtk(m, true)},
      {"c.vtu", test::vtu(m, test::VtuMode::Ascii)},
      {"d.vtu", test::vtu(m, test::VtuMode::Base64)},
      {"e.vtu", test::vtu(m, test::VtuMode::Zlib)},
      {"f.vtu", test::vtu(m, test::VtuMode::Appended)},
      {"g.msh", test::gmsh(m, false)},
      {"h.msh", test::gmsh(m, true)}};
  for (const auto& [name, text] : files) {
    test::writeText(dir.file(name), text);
    expectSameMesh(loadTetMesh(dir.file(name), "", "field"), m, name);
  }
}

TEST(MeshReaders, AConnectivityIdBeyondIntegersIsRefused) {
  // A fuzzer's find: converting 4e119 to an integer id was undefined behaviour.
  TempDir dir;
  std::string text = test::vtu(referenceMesh(), test::VtuMode::Ascii);
  const std::size_t array = text.find("Name=\"connectivity\"");
  ASSERT_NE(array, std::string::npos);
  const std::size_t first = text.find('>', array) + 1;
  text.replace(first, text.find_first_of(" \n<", first) - first, "4e119");
  test::writeText(dir.file("huge.vtu"), text);
  try {
    loadTetMesh(dir.file("huge.vtu"), "", "field");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("connectivity"), std::string::npos) << e.what();
  }
}

TEST(MeshReaders, ALegacyVtkCellEntryBeyondIntegersIsRefused) {
  // A fuzzer's find (fuzz_vtk_mesh): 4.4e24 in CELLS was converted to an integer id, undefined
  // behaviour; the same in VTK 5.1's OFFSETS and CONNECTIVITY, and as a cell's point count.
  TempDir dir;
  const std::string head =
      "# vtk DataFile Version 5.1\nfuzz\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string tail =
      "CELL_TYPES 1\n10\nPOINT_DATA 4\nSCALARS v double 1\n"
      "LOOKUP_TABLE default\n0 1 2 3\n";
  const std::pair<std::string, std::string> cases[] = {
      {"CELLS 1 5\n4 0 4444444444444444444444441 2 3\n", "CELLS"},
      {"CELLS 1 5\n4e30 0 1 2 3\n", "CELLS"},
      {"CELLS 2 4\nOFFSETS vtktypeint64\n0 4e30\nCONNECTIVITY vtktypeint64\n0 1 2 3\n", "OFFSETS"},
      {"CELLS 2 4\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n0 -1e300 2 3\n",
       "CONNECTIVITY"}};
  for (const auto& [cells, list] : cases) {
    test::writeText(dir.file("huge.vtk"), head + cells + tail);
    try {
      loadTetMesh(dir.file("huge.vtk"), "", "field");
      ADD_FAILURE() << "accepted " << cells;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(list + " holds"), std::string::npos) << e.what();
    }
  }
  // The file itself is good with a whole id.
  test::writeText(dir.file("good.vtk"), head + "CELLS 1 5\n4 0 1 2 3\n" + tail);
  EXPECT_EQ(loadTetMesh(dir.file("good.vtk"), "", "field").tets.size(), 1u);
}

TEST(MeshReaders, GmshElementNodeDataIsAveragedOntoNodes) {
  // What Gmsh's own views write (e.g. Plugin(MathEval)): one value per node of each element.
  // A continuous field gives every copy of a node the same value, so the mean is exact.
  TempDir dir;
  const FemMesh m = referenceMesh();
  for (bool v41 : {false, true}) {
    std::string text = test::gmsh(m, v41);
    text.erase(text.find("$NodeData"));
    text +=
        "$ElementNodeData\n1\n\"view\"\n1\n0.0\n3\n0\n1\n" + std::to_string(m.cells.size()) + "\n";
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      text += std::to_string(100 + c) + " " + std::to_string(m.cells[c].size());
      for (auto n : m.cells[c]) text += " " + std::to_string(m.values[n]);
      text += "\n";
    }
    test::writeText(dir.file("e.msh"), text + "$EndElementNodeData\n");
    const TetMesh t = loadTetMesh(dir.file("e.msh"), "view", "field");
    for (std::size_t tet = 0; tet < t.tets.size(); ++tet)
      for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(t.values[t.tets[tet][i]], m.values[m.cells[tet][i]], 1e-5);
    // A node count that disagrees with the element is refused.
    const auto at = text.find("100 4 ", text.find("$ElementNodeData"));
    test::writeText(dir.file("bad.msh"),
                    text.substr(0, at) + "100 3 " + text.substr(at + 6) + "$EndElementNodeData\n");
    EXPECT_THROW(loadTetMesh(dir.file("bad.msh"), "view", "field"), InputError);
  }
}

TEST(MeshReaders, QuadraticTetsUseCornersAndCellDataIsAveraged) {
  TempDir dir;
  FemMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}};
  // Two quadratic tets sharing face (0,1,2); mid-edge nodes appended after the corners.
  auto mid = [&](int a, int b) {
    m.points.push_back(0.5 * (m.points[a] + m.points[b]));
    return std::int64_t(m.points.size() - 1);
  };
  std::vector<std::int64_t> t1 = {0, 1, 2, 3}, t2 = {0, 2, 1, 4};
  for (auto* t : {&t1, &t2}) {
    const auto c = *t;
    for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}})
      t->push_back(mid(int(c[a]), int(c[b])));
  }
  m.cells = {t1, t2};
  m.types = {24, 24};
  m.perCell = true;
  m.values = {2.0, 6.0};
  test::writeText(dir.file("q.vtu"), test::vtu(m, test::VtuMode::Zlib));
  const TetMesh t = loadTetMesh(dir.file("q.vtu"), "", "field");
  ASSERT_EQ(t.nodes.size(), 5u);  // corners only
  ASSERT_EQ(t.tets.size(), 2u);
  for (std::size_t n = 0; n < t.nodes.size(); ++n) {
    const Vec3d& p = t.nodes[n];
    const double want = p == Vec3d(0, 0, 1)    ? 2
                        : p == Vec3d(0, 0, -1) ? 6
                                               : 4;  // shared nodes: mean
    EXPECT_EQ(t.values[n], want) << p;
  }
  EXPECT_TRUE(t.arrayWasPerCell);
}

TEST(MeshReaders, MalformedFilesExitTwoWithTheFileAndPath) {
  TempDir dir;
  const FemMesh good = referenceMesh();
  FemMesh outOfRange = good;
  outOfRange.cells[3][2] = 999;
  const std::string text = test::legacyVtk(good, false);
  std::string wrongCount = text;
  wrongCount.replace(wrongCount.find("CELL_TYPES 12"), 13, "CELL_TYPES 11");
  const std::string binary = test::legacyVtk(good, true);
  const std::string zlib = test::vtu(good, test::VtuMode::Zlib);
  std::string badZlib = zlib;
  badZlib[badZlib.find("eJ") + 6] ^= 0x5;  // corrupts a compressed block
  // Counts that overflow arithmetic: a CELLS count whose triple wraps a 64-bit
  // integer, a NumberOfPoints near 2^64.
  std::string hugeCells = text;
  const auto cellsAt = hugeCells.find("CELLS ");
  hugeCells.replace(cellsAt, hugeCells.find(' ', cellsAt + 6) - cellsAt,
                    "CELLS 6148914691236517206");
  std::string hugePoints = test::vtu(good, test::VtuMode::Ascii);
  const auto pointsAt = hugePoints.find("NumberOfPoints=\"") + 16;
  hugePoints.replace(pointsAt, hugePoints.find('"', pointsAt) - pointsAt, "18446744073709551615");
  // A duplicated element tag (was accepted, the second cell silently renumbered) and a cell type
  // past a byte (266 was truncated to 10, a tet).
  std::string dupTag = test::gmsh(good, false);
  dupTag.replace(dupTag.find("\n101 "), 5, "\n100 ");
  std::string wideType = test::vtu(good, test::VtuMode::Ascii);
  const auto typesAt = wideType.find("format=\"ascii\">", wideType.find("Name=\"types\"")) + 15;
  wideType.replace(typesAt, 3, "266 ");
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"duptag.msh", dupTag, "element 100 defined twice"},
      {"widetype.vtu", wideType, "type 266"},
      {"hugecells.vtk", hugeCells, "exceeds the file"},
      {"hugepoints.vtu", hugePoints, "impossible"},
      {"range.vtk", test::legacyVtk(outOfRange, false), "out of range"},
      {"count.vtk", wrongCount, "CELL_TYPES"},
      {"truncated.vtk", binary.substr(0, binary.size() / 2), "ends"},
      {"truncated.vtu", zlib.substr(0, zlib.size() / 2), "XML"},
      {"zlib.vtu", badZlib, "DataArray"},
      {"truncated.msh", test::gmsh(good, true).substr(0, 300), "exceeds the file"},
      {"noarray.vtu", test::vtu(good, test::VtuMode::Ascii), "no array named"}};
  for (const auto& [name, body, expect] : cases) {
    test::writeText(dir.file(name), body);
    const std::string scene = dir.file(name + ".json");
    json js = {{"field", {{"type", "mesh"}, {"file", name}}}};
    if (name == "noarray.vtu") js["field"]["array"] = "missing";
    test::writeText(scene, js.dump());
    std::string err;
    EXPECT_EQ(test::runFieldray("render " + scene + " -o " + dir.file("out.png"), &err), 2) << name;
    EXPECT_NE(err.find("fieldray: error: "), std::string::npos) << err;
    EXPECT_NE(err.find(name), std::string::npos) << err;
    // A missing array is the "array" key's fault, anything else the file's.
    EXPECT_NE(err.find(name == "noarray.vtu" ? "field.array" : "field.file"), std::string::npos)
        << err;
    EXPECT_NE(err.find(expect), std::string::npos) << name << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(test::fs::exists(dir.file("out.png")));
  }
}

TEST(MeshConvert, VoxelsInsideTheMeshHoldTheFieldAndTheNotchStaysEmpty) {
  TempDir dir;
  // The L of the non-convex test, with a linear field; voxel centres at multiples of 0.25.
  const test::LinearField f = dyadicField();
  const FemMesh l = test::kuhnMesh({2, 2, 1}, 1, Vec3d(0, 0, 0), f,
                                   [](int i, int j, int) { return !(i == 1 && j == 1); });
  test::writeText(dir.file("l.vtu"), test::vtu(l, test::VtuMode::Zlib));
  std::string err;
  EXPECT_EQ(test::runFieldray("convert " + dir.file("l.vtu") + " " + dir.file("l.vdb"), &err), 2);
  EXPECT_NE(err.find("--voxel-size"), std::string::npos) << err;
  ASSERT_EQ(
      test::runFieldray(
          "convert " + dir.file("l.vtu") + " " + dir.file("l.vdb") + " --voxel-size 0.25", &err),
      0)
      << err;
  openvdb::initialize();
  openvdb::io::File file(dir.file("l.vdb"));
  file.open();
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("density"));
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->voxelSize(), openvdb::Vec3d(0.25, 0.25, 0.25));
  auto acc = grid->getConstAccessor();
  int active = 0;
  for (int k = -1; k <= 5; ++k)
    for (int j = -1; j <= 9; ++j)
      for (int i = -1; i <= 9; ++i) {
        const Vec3d x = Vec3d(i, j, k) * 0.25;
        const bool inL = x.x() >= 0 && x.y() >= 0 && x.z() >= 0 && x.z() <= 1 && x.x() <= 2 &&
                         x.y() <= 2 && !(x.x() > 1 && x.y() > 1);
        const openvdb::Coord c(i, j, k);
        EXPECT_EQ(acc.isValueOn(c), inL) << x;
        if (inL) {
          EXPECT_NEAR(acc.getValue(c), f(x), 1e-6) << x;
          ++active;
        }
      }
  EXPECT_EQ(grid->activeVoxelCount(), openvdb::Index64(active));
  // Rendering the VDB sees the same field: trilinear between exact samples of a linear field.
  json js = {{"field", {{"type", "vdb"}, {"file", "l.vdb"}, {"range", {0.0, 2.0}}}},
             {"fit", "none"},
             {"model", {{"tau", 1.5}, {"gamma", 1.0}, {"step", 0.1}}}};
  const auto vdbScene = buildScene(parseScene(js, dir.file("vdb.json")));
  const auto meshScene = buildMeshScene(
      dir, "l.vtu", {{"field", {{"range", {0.0, 2.0}}}}, {"model", {{"gamma", 1.0}}}});
  const WorldRay ray(Vec3d(0.4, 0.3, 3), Vec3d(0, 0, -1));
  const PropertySet a = traceRay(*vdbScene, ray), b = traceRay(*meshScene, ray);
  EXPECT_NEAR(a.Lambda, b.Lambda, 1e-6);
  EXPECT_NEAR(a.C, b.C, 1e-6);
}

TEST(MeshRealData, PostAndBracketLoadWithTheirDocumentedSizes) {
  const std::string post = test::sharedData("fem/post.vtk"),
                    bracket = test::sharedData("fem/kiefer_bracket_quadtet.vtu");
  if (post.empty() || bracket.empty()) GTEST_SKIP() << "../shared/data/fem absent";
  const TetMesh p = loadTetMesh(post, "Pressure", "field");
  EXPECT_EQ(p.nodes.size(), 2288u);
  EXPECT_EQ(p.tets.size(), 8750u);
  const auto [pmin, pmax] = std::minmax_element(p.values.begin(), p.values.end());
  EXPECT_NEAR(*pmin, 0.355, 5e-4);
  EXPECT_NEAR(*pmax, 1.641, 5e-4);
  const TetMesh b = loadTetMesh(bracket, "", "field");
  EXPECT_EQ(b.tets.size(), 56786u);
  EXPECT_TRUE(b.arrayWasPerCell);
  EXPECT_LT(b.nodes.size(), 102578u);  // mid-edge nodes dropped
  const auto [bmin, bmax] = std::minmax_element(b.values.begin(), b.values.end());
  EXPECT_GE(*bmin, 0.014);  // node means lie within the cell range 0.014 .. 23.269
  EXPECT_LE(*bmax, 23.27);
  // The tet walk crosses the whole bracket: a render covers pixels and stays finite.
  FieldDesc desc;
  desc.file = bracket;
  const TetMeshField field = TetMeshField::fromMesh(b, desc.file, desc.path);
  EXPECT_GT(field.boundaryFaces.size(), 1000u);
  std::string err;
  EXPECT_EQ(test::runFieldray("info " + bracket, &err), 0) << err;

  // On the real bracket: along every ray of a render the walk covers exactly the intervals
  // Embree found — no length lost at edges, vertices or cracks, none counted twice.
  json js = {{"field", {{"type", "mesh"}, {"file", bracket}}},
             {"image", {{"width", 96}, {"height", 96}}},
             {"camera",
              {{"eye", {1.3, -1.6, 1.4}}, {"target", {0, 0, 0}}, {"up", {0, 0, 1}}, {"fov", 34}}}};
  const auto scene = buildScene(parseScene(js, "bracket.json"));
  const auto& mesh = std::get<TetMeshField>(scene->data->field);
  const Camera camera(scene->view.camera, 96, 96);
  BoundaryScratch scratch;
  std::vector<RayInterval> intervals;
  int covered = 0;
  double worst = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const WorldRay ray = camera.pixelRay(x, y);
      scene->data->boundary->intervals(ray, scene->view.clips, scratch, intervals);
      for (const RayInterval& iv : intervals) {
        double walked = 0, last = iv.t0;
        mesh.walk(ray.eye(), ray.dir(), iv.t0, iv.t1, iv.entryPrim,
                  [&](std::int32_t, double a, double b) {
                    EXPECT_NEAR(a, last, 1e-12);  // contiguous
                    walked += b - a;
                    last = b;
                  });
        worst = std::max(worst, std::abs(walked - (iv.t1 - iv.t0)));
        ++covered;
      }
    }
  EXPECT_GT(covered, 1000);
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(test::runFieldray("info " + post, &err), 0) << err;
}

}  // namespace
}  // namespace fieldray
