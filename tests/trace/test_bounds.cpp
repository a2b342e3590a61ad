// Bounded solids: fields shown inside or outside closed meshes, with exact chords
// against polyhedra built here, on a constant field, so A = 1 − e^(−τ c^γ chord) per pixel.
#include <gtest/gtest.h>

#include <cmath>

#include "fieldray/io/image/image_io.h"
#include "fieldray/io/mesh/mesh_io.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/camera.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"
#include "mesh_util.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using test::TempDir;

constexpr double kTau = 1.5, kGamma = 2, kC = 0.625;  // exact in float32

/// A constant field c on the box [−2, 2]³ (fit none), orthographic camera along −z.
json boundedScene(const TempDir& dir, const json& bounds) {
  test::writeRawFloat(dir.file("c.raw"), 5, 5, 5, [](int, int, int) { return kC; });
  return json{{"field",
               {{"type", "raw"},
                {"file", "c.raw"},
                {"dims", {5, 5, 5}},
                {"dtype", "float32"},
                {"origin", {-2, -2, -2}},
                {"range", {0, 1}}}},
              {"fit", "none"},
              {"camera", {{"projection", "orthographic"}, {"eye", {0, 0, 5}}, {"height", 4}}},
              {"image", {{"width", 8}, {"height", 8}}},
              {"model", {{"tau", kTau}, {"gamma", kGamma}, {"step", 0.7}}},
              {"bounds", bounds}};
}

std::unique_ptr<Scene> build(const json& s, const TempDir& dir) {
  return buildScene(parseScene(s, dir.file("scene.json")));
}

double opacityOf(double chord) { return 1 - std::exp(-kTau * std::pow(kC, kGamma) * chord); }

/// Pixel centre (x, y) of the 8×8 orthographic view: x = −1.75 … 1.75, y = 1.75 … −1.75.
Vec3d pixelCentre(int x, int y) { return Vec3d(-1.75 + 0.5 * x, 1.75 - 0.5 * y, 5); }

TEST(Bounds, CubeWithDiagonalsUnderPixelCentresCountsEdgesOnce) {
  TempDir dir;
  // boxMesh splits every face along the diagonal x = y (front and back), which the pixel
  // centres with x + y = 7 lie exactly on.
  test::writeObj(dir.file("cube.obj"), boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)));
  const auto scene = build(boundedScene(dir, {{{"mesh", "cube.obj"}}}), dir);
  const PropertyImage img = renderProperties(*scene);
  int onDiagonal = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const Vec3d p = pixelCentre(x, y);
      const bool inside = std::abs(p.x()) < 1 && std::abs(p.y()) < 1;
      onDiagonal += inside && p.x() == p.y();
      EXPECT_NEAR(img.A[y * 8 + x], inside ? opacityOf(2) : 0, 1e-6) << x << "," << y;
      EXPECT_NEAR(img.C[y * 8 + x], inside ? 5 : 0, 1e-5);
    }
  EXPECT_EQ(onDiagonal, 4);
}

TEST(Bounds, IcosphereChordsAreExactForEveryReader) {
  TempDir dir;
  const TriangleMesh sphere = test::icosphere(Vec3d(0.1, -0.2, 0.05), 1.6, 2);
  test::writeObj(dir.file("s.obj"), sphere);
  test::writePly(dir.file("s.ply"), sphere);
  test::writeStl(dir.file("s.stl"), sphere);  // one vertex per corner: welded on load
  for (const char* file : {"s.obj", "s.ply", "s.stl"}) {
    json s = boundedScene(dir, {{{"mesh", file}}});
    s["camera"] = {
        {"projection", "perspective"}, {"eye", {1.5, 1.0, 6}}, {"target", {0, 0, 0}}, {"fov", 40}};
    s["image"] = {{"width", 24}, {"height", 24}};
    const auto scene = build(s, dir);
    const PropertyImage img = renderProperties(*scene);
    const Camera camera(scene->view.camera, 24, 24);
    int hits = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        const WorldRay ray = camera.pixelRay(x, y);
        double t0, t1, b0, b1;
        double chord = 0;
        if (test::convexChord(sphere, ray.eye(), ray.dir(), t0, t1) &&
            test::convexChord(boxMesh(Vec3d(-2, -2, -2), Vec3d(2, 2, 2)), ray.eye(), ray.dir(), b0,
                              b1))
          chord = std::max(0.0, std::min(t1, b1) - std::max(t0, b0));
        hits += chord > 0;
        // assimp reads vertices as float (ai_real), and A is stored as float.
        EXPECT_NEAR(img.A[y * 24 + x], opacityOf(chord), 2e-6) << file << " " << x << "," << y;
      }
    EXPECT_GT(hits, 100) << file;
  }
}

TEST(Bounds, HollowShellInsideOneOutsideTheOther) {
  TempDir dir;
  test::writeObj(dir.file("outer.obj"), boxMesh(Vec3d(-1.5, -1.5, -1.5), Vec3d(1.5, 1.5, 1.5)));
  test::writeObj(dir.file("inner.obj"), boxMesh(Vec3d(-0.9, -0.9, -0.9), Vec3d(0.9, 0.9, 0.9)));
  const auto scene = build(
      boundedScene(dir, {{{"mesh", "outer.obj"}}, {{"mesh", "inner.obj"}, {"side", "outside"}}}),
      dir);
  const PropertyImage img = renderProperties(*scene);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const Vec3d p = pixelCentre(x, y);
      const double m = std::max(std::abs(p.x()), std::abs(p.y()));
      const double chord = m < 0.9 ? 3 - 1.8 : (m < 1.5 ? 3 : 0);
      EXPECT_NEAR(img.A[y * 8 + x], opacityOf(chord), 1e-6) << x << "," << y;
      // Two disjoint intervals [3.5, 4.1] and [5.9, 6.5]: the centroid is still their middle.
      if (chord > 0) {
        EXPECT_NEAR(img.C[y * 8 + x], 5, 1e-5);
      }
    }
}

TEST(Bounds, EyeInsideTheMesh) {
  TempDir dir;
  const TriangleMesh sphere = test::icosphere(Vec3d(0, 0, 0), 1.5, 2);
  test::writeObj(dir.file("s.obj"), sphere);
  const auto scene = build(boundedScene(dir, {{{"mesh", "s.obj"}}}), dir);
  for (const Vec3d& d : {Vec3d(1, 0, 0), Vec3d(0.3, -0.5, 0.8), Vec3d(-0.2, 0.1, -1)}) {
    Vec3d u = d;
    u.normalize();
    const Vec3d eye(0.2, 0.3, -0.1);
    double t0, t1;
    ASSERT_TRUE(test::convexChord(sphere, eye, u, t0, t1));
    EXPECT_EQ(t0, 0);
    EXPECT_NEAR(traceRay(*scene, WorldRay(eye, u)).A, opacityOf(t1), 1e-7);  // float vertices
  }
}

TEST(Bounds, ClipPlanesCutAwayTheFrontHalf) {
  TempDir dir;
  test::writeObj(dir.file("cube.obj"), boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)));
  json s = boundedScene(dir, {{{"mesh", "cube.obj"}}});
  s["clip"] = {{{"point", {0, 0, 0.25}}, {"normal", {0, 0, 2}}}};
  const auto scene = build(s, dir);
  const PropertySet p = traceRay(*scene, WorldRay(Vec3d(0.3, 0.2, 5), Vec3d(0, 0, -1)));
  EXPECT_NEAR(p.A, opacityOf(1.25), 1e-9);  // z from 0.25 down to −1
  EXPECT_NEAR(p.C, 5 - (0.25 - 1.25 / 2), 1e-9);
  // An oblique plane: the kept chord ends where the ray meets it.
  s["clip"] = {{{"point", {0, 0, 0}}, {"normal", {1, 0, 1}}}};
  const auto oblique = build(s, dir);
  const PropertySet q = traceRay(*oblique, WorldRay(Vec3d(0.5, 0, 5), Vec3d(0, 0, -1)));
  EXPECT_NEAR(q.A, opacityOf(-0.5 + 1), 1e-9);  // keeps x + z <= 0: z from −0.5 to −1
}

TEST(Bounds, TransformMovesTheMeshIntoTheFieldsWorld) {
  TempDir dir;
  test::writeObj(dir.file("unit.obj"), boxMesh(Vec3d(0, 0, 0), Vec3d(1, 1, 1)));
  const json transform = {{"scale", 2}, {"rotate", {0, 0, 90}}, {"translate", {1, -1, -1}}};
  json s = boundedScene(dir, json::array({{{"mesh", "unit.obj"}, {"transform", transform}}}));
  // scale → [0,2]³, rotate 90° about z → x ∈ [−2,0], y ∈ [0,2], translate → x ∈ [−1,1], y ∈ [−1,1],
  // z ∈ [−1,1]
  const auto scene = build(s, dir);
  EXPECT_NEAR(traceRay(*scene, WorldRay(Vec3d(0.9, 0.9, 5), Vec3d(0, 0, -1))).A, opacityOf(2),
              1e-9);
  EXPECT_EQ(traceRay(*scene, WorldRay(Vec3d(1.1, 0, 5), Vec3d(0, 0, -1))).A, 0);
  s["bounds"][0]["transform"] = {
      {"matrix", {{2, 0, 0, -1}, {0, 2, 0, -1}, {0, 0, 2, -1}, {0, 0, 0, 1}}}};
  const auto matrix = build(s, dir);
  EXPECT_NEAR(traceRay(*matrix, WorldRay(Vec3d(-0.9, 0.9, 5), Vec3d(0, 0, -1))).A, opacityOf(2),
              1e-9);
}

TEST(Bounds, UnitFitMovesMeshesWithTheField) {
  TempDir dir;
  test::writeObj(dir.file("cube.obj"), boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)));
  json s = boundedScene(dir, {{{"mesh", "cube.obj"}}});
  s["fit"] = "unit";  // the extent [−2,2]³ becomes [−0.5,0.5]³, the cube [−0.25,0.25]³
  const auto scene = build(s, dir);
  EXPECT_NEAR(traceRay(*scene, WorldRay(Vec3d(0.2, -0.2, 3), Vec3d(0, 0, -1))).A, opacityOf(0.5),
              1e-9);
  EXPECT_EQ(traceRay(*scene, WorldRay(Vec3d(0.3, 0, 3), Vec3d(0, 0, -1))).A, 0);
}

std::string buildError(const json& s, const TempDir& dir) {
  try {
    build(s, dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Bounds, OpenAndInconsistentMeshesAreRefused) {
  TempDir dir;
  TriangleMesh open = boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1));
  open.triangles.pop_back();
  test::writeObj(dir.file("open.obj"), open);
  const std::string e1 = buildError(boundedScene(dir, {{{"mesh", "open.obj"}}}), dir);
  EXPECT_NE(e1.find("open.obj: bounds[0].mesh: mesh is not closed: 3 open edges"),
            std::string::npos)
      << e1;
  TriangleMesh twisted = boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1));
  std::swap(twisted.triangles[3][1], twisted.triangles[3][2]);
  test::writeObj(dir.file("twisted.obj"), twisted);
  const std::string e2 = buildError(boundedScene(dir, {{{"mesh", "twisted.obj"}}}), dir);
  EXPECT_NE(e2.find("not consistently oriented: 3 edges"), std::string::npos) << e2;
  test::writeText(dir.file("junk.obj"), "this is not a mesh\n");
  EXPECT_NE(
      buildError(boundedScene(dir, {{{"mesh", "junk.obj"}}}), dir).find("junk.obj: bounds[0].mesh"),
      std::string::npos);
  EXPECT_NE(buildError(boundedScene(dir, {{{"mesh", "none.obj"}}}), dir).find("cannot open"),
            std::string::npos);
}

TEST(Bounds, InwardMeshIsFlippedAndDegenerateTrianglesAreHarmless) {
  TempDir dir;
  TriangleMesh inward = boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1));
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  inward.triangles.push_back({0, 0, 5});  // repeated vertex
  test::writeObj(dir.file("in.obj"), inward);
  const auto scene = build(boundedScene(dir, {{{"mesh", "in.obj"}}}), dir);
  ASSERT_EQ(scene->data->warnings.size(), 2u);
  EXPECT_NE(scene->data->warnings[0].find("flipped"), std::string::npos);
  const PropertyImage img = renderProperties(*scene);
  for (std::size_t i = 0; i < img.pixelCount(); ++i)
    ASSERT_TRUE(std::isfinite(img.A[i]) && std::isfinite(img.C[i]));
  EXPECT_NEAR(img.A[3 * 8 + 3], opacityOf(2), 1e-6);
}

TEST(Bounds, SurfacesCompositeFrontToBack) {
  TempDir dir;
  test::writeObj(dir.file("cube.obj"), boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)));
  json s = boundedScene(
      dir, {{{"mesh", "cube.obj"}, {"surface", {{"opacity", 0.5}, {"color", {1, 0.5, 0}}}}}});
  const auto scene = build(s, dir);
  const PropertyImage img = renderProperties(*scene);
  ASSERT_TRUE(img.hasSurfaces());
  const std::size_t in = 3 * 8 + 3, out = 0;
  // Two faces hit head-on (shade 1): S = 0.5 c + 0.5·0.5 c, T = 0.25. The field's light all
  // lies between them, so it is seen through the front face only: W = 0.5.
  EXPECT_NEAR(img.surfaceR[in], 0.75, 1e-6);
  EXPECT_NEAR(img.surfaceG[in], 0.375, 1e-6);
  EXPECT_NEAR(img.surfaceT[in], 0.25, 1e-6);
  EXPECT_NEAR(img.surfaceW[in], 0.5, 1e-6);
  EXPECT_EQ(img.surfaceR[out], 0);
  EXPECT_EQ(img.surfaceT[out], 1);
}

TEST(Bounds, RealMeshSpotIsClosed) {
  const std::string spot = test::sharedData("meshes/spot.obj");
  if (spot.empty()) GTEST_SKIP() << "../shared/data is absent";
  TriangleMesh mesh = loadTriangleMesh(spot, "bounds[0].mesh");
  const MeshReport report = checkClosedMesh(mesh, spot, "bounds[0].mesh");
  EXPECT_EQ(mesh.triangles.size(), 5856u);
  EXPECT_EQ(mesh.vertices.size(), 2930u);
  EXPECT_GT(report.volume, 0);
}

}  // namespace
}  // namespace fieldray
