// Embree intervals of the extent: exact chords, rays through shared edges and vertices counted
// once, the eye inside, misses.
#include <gtest/gtest.h>

#include <cmath>

#include "fieldray/trace/boundary_scene.h"

namespace fieldray {
namespace {

class BoxTest : public ::testing::Test {
 protected:
  BoxTest() {
    scene.addMesh(boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)), BoundaryScene::Side::Inside);
    scene.commit();
  }
  std::vector<RayInterval> run(const Vec3d& o, Vec3d d) {
    d.normalize();
    std::vector<RayInterval> out;
    scene.intervals(WorldRay(o, d), {}, scratch, out);
    return out;
  }
  BoundaryScene scene;
  BoundaryScratch scratch;
};

TEST_F(BoxTest, AxisRayChordIsExact) {
  const auto iv = run(Vec3d(0.3, -0.2, 5), Vec3d(0, 0, -1));
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_DOUBLE_EQ(iv[0].t0, 4);
  EXPECT_DOUBLE_EQ(iv[0].t1, 6);
}

TEST_F(BoxTest, RaysThroughFaceDiagonalsAndVerticesCountOnce) {
  // Each face is two triangles sharing the diagonal x = y; rays along it hit both.
  for (double s : {-0.5, 0.0, 0.25, 0.999}) {
    const auto iv = run(Vec3d(s, s, 5), Vec3d(0, 0, -1));
    ASSERT_EQ(iv.size(), 1u) << s;
    EXPECT_NEAR(iv[0].t1 - iv[0].t0, 2, 1e-12);
  }
  // Through two opposite vertices of the box (the space diagonal).
  const auto iv = run(Vec3d(3, 3, 3), Vec3d(-1, -1, -1));
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_NEAR(iv[0].t1 - iv[0].t0, 2 * std::sqrt(3.0), 1e-12);
  // Through a box edge and out of the opposite edge.
  const auto edge = run(Vec3d(3, 3, 0.2), Vec3d(-1, -1, 0));
  ASSERT_EQ(edge.size(), 1u);
  EXPECT_NEAR(edge[0].t1 - edge[0].t0, 2 * std::sqrt(2.0), 1e-12);
}

TEST_F(BoxTest, ObliqueChordMatchesTheSlabMethod) {
  const Vec3d o(2.5, -1.7, 3.1);
  Vec3d d(-0.6, 0.35, -0.7);
  d.normalize();
  double t0 = 0, t1 = 1e300;
  for (int a = 0; a < 3; ++a) {
    const double ta = (-1 - o[a]) / d[a], tb = (1 - o[a]) / d[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  const auto iv = run(o, d);
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_NEAR(iv[0].t0, t0, 1e-12);
  EXPECT_NEAR(iv[0].t1, t1, 1e-12);
}

TEST_F(BoxTest, EyeInsideStartsAtZero) {
  const auto iv = run(Vec3d(0.2, 0.1, 0.3), Vec3d(1, 0, 0));
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_EQ(iv[0].t0, 0);
  EXPECT_NEAR(iv[0].t1, 0.8, 1e-12);
}

TEST_F(BoxTest, MissesAndRaysPointingAway) {
  EXPECT_TRUE(run(Vec3d(0, 2, 5), Vec3d(0, 0, -1)).empty());
  EXPECT_TRUE(run(Vec3d(0, 0, 5), Vec3d(0, 0, 1)).empty());
}

TEST(BoundaryScene, OutsideSideKeepsTheComplement) {
  // Inside the big box, outside the small one: a hollow shell gives two intervals.
  BoundaryScene scene;
  scene.addMesh(boxMesh(Vec3d(-2, -2, -2), Vec3d(2, 2, 2)), BoundaryScene::Side::Inside);
  scene.addMesh(boxMesh(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)), BoundaryScene::Side::Outside);
  scene.commit();
  BoundaryScratch scratch;
  std::vector<RayInterval> out;
  scene.intervals(WorldRay(Vec3d(0, 0, 5), Vec3d(0, 0, -1)), {}, scratch, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(out[0].t0, 3);
  EXPECT_DOUBLE_EQ(out[0].t1, 4);
  EXPECT_DOUBLE_EQ(out[1].t0, 6);
  EXPECT_DOUBLE_EQ(out[1].t1, 7);
}

}  // namespace
}  // namespace fieldray
