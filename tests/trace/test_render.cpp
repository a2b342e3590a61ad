// The whole pipeline (parse → build → Embree extent → traversal → integrator) against closed
// forms, on grids the tests write themselves.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/render.h"
#include "test_truth.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::chord;
using test::LinearField;
using test::linearTruth;
using test::TempDir;
using json = nlohmann::json;

std::unique_ptr<Scene> build(const json& scene, const TempDir& dir) {
  return buildScene(parseScene(scene, dir.file("scene.json")));
}

json rawScene(const std::string& file, int nx, int ny, int nz, const json& spacing) {
  return json{{"field",
               {{"type", "raw"},
                {"file", file},
                {"dims", {nx, ny, nz}},
                {"dtype", "float32"},
                {"spacing", spacing}}},
              {"fit", "none"},
              {"image", {{"width", 16}, {"height", 12}}},
              {"model", {{"tau", 1.5}, {"gamma", 2.0}, {"step", 0.5}}}};
}

TEST(Render, ConstantFieldOrthographicAxisRays) {
  TempDir dir;
  const double c = 0.6;
  test::writeRawFloat(dir.file("c.raw"), 5, 4, 6, [&](int, int, int) { return c; });
  json s = rawScene("c.raw", 5, 4, 6, {0.5, 0.25, 1.0});
  s["field"]["range"] = {0, 1};
  s["camera"] = {{"projection", "orthographic"},
                 {"eye", {1, 0.375, 10}},
                 {"target", {1, 0.375, 0}},
                 {"height", 1.0}};
  const auto scene = build(s, dir);
  const PropertyImage img = renderProperties(*scene);
  const double tau = 1.5, gamma = 2, L = 5.0;  // z extent (6 − 1) · 1
  int covered = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::size_t i = std::size_t(y) * img.width + x;
      // Pixel centres: x in 1 ± 0.667, y in 0.375 ± 0.5; the box is [0,2]×[0,0.75].
      const double wy = 0.375 + 0.5 - (y + 0.5) / img.height;
      if (wy < 0 || wy > 0.75) {
        EXPECT_EQ(img.A[i], 0) << x << "," << y;
        continue;
      }
      ++covered;
      EXPECT_NEAR(img.A[i], 1 - std::exp(-tau * std::pow(c, gamma) * L), 1e-6);
      EXPECT_NEAR(img.I[i], img.A[i] / tau, 1e-6);
      EXPECT_NEAR(img.C[i], 10 - 2.5, 1e-5);  // chord midpoint: z from 5 to 0
      EXPECT_NEAR(img.D[i], 5, 1e-5);         // the plateau starts at entry
      EXPECT_NEAR(img.M[i], c, 1e-6);
    }
  EXPECT_GT(covered, 50);
}

class LinearFieldTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::writeRawFloat(dir.file("lin.raw"), nx, ny, nz, [&](int i, int j, int k) {
      return field(Vec3d(i * spacing[0], j * spacing[1], k * spacing[2]));
    });
    lo = field(Vec3d(0, 0, (nz - 1) * spacing[2]));
    hi = field(Vec3d((nx - 1) * spacing[0], (ny - 1) * spacing[1], 0));
    boxHi = Vec3d((nx - 1) * spacing[0], (ny - 1) * spacing[1], (nz - 1) * spacing[2]);
  }
  json scene(double step) {
    json s = rawScene("lin.raw", nx, ny, nz, {spacing[0], spacing[1], spacing[2]});
    s["model"]["step"] = step;
    return s;
  }
  void expectTruth(const Scene& scene, const Vec3d& o, Vec3d d) {
    d.normalize();
    double t0, t1;
    ASSERT_TRUE(chord(o, d, Vec3d(0, 0, 0), boxHi, t0, t1));
    const PropertySet got = traceRay(scene, WorldRay(o, d));
    const PropertySet want = linearTruth(field, lo, hi, o, d, t0, t1, 1.5, 2.0);
    // Exact up to the float32 rounding of the stored samples (relative 6e-8, amplified by γ).
    EXPECT_NEAR(got.Lambda, want.Lambda, 1e-6 * want.Lambda);
    EXPECT_NEAR(got.A, want.A, 1e-6 * want.A);
    EXPECT_NEAR(got.I, want.I, 1e-6 * want.I);
    EXPECT_NEAR(got.C, want.C, 1e-7 * std::abs(want.C));
    EXPECT_NEAR(got.M, want.M, 1e-6);
    EXPECT_NEAR(got.D, want.D, 1e-9 * (1 + want.D));
  }

  TempDir dir;
  LinearField field;
  int nx = 7, ny = 5, nz = 6;
  Vec3d spacing{0.5, 0.7, 0.4}, boxHi;
  double lo = 0, hi = 1;
};

TEST_F(LinearFieldTest, ExactAtACoarseStepOnAxisAndObliqueRays) {
  for (double step : {0.25, 3.7, 50.0}) {
    const auto s = build(scene(step), dir);
    expectTruth(*s, Vec3d(1.3, 1.1, 9), Vec3d(0, 0, -1));
    expectTruth(*s, Vec3d(-4, 1.2, 0.9), Vec3d(1, 0, 0));
    expectTruth(*s, Vec3d(-2, -1.5, 6), Vec3d(0.8, 0.7, -1));
    expectTruth(*s, Vec3d(6, 5, -3), Vec3d(-4.5, -3.6, 4));
    expectTruth(*s, Vec3d(1.5, 1.4, 1.0), Vec3d(0.3, -1, 0.2));  // eye inside the extent
  }
}

TEST_F(LinearFieldTest, BothProjectionsThroughTheCamera) {
  for (const char* projection : {"perspective", "orthographic"}) {
    json js = scene(2.0);
    js["camera"] = {{"projection", projection},
                    {"eye", {4.5, 3.6, 7.0}},
                    {"target", {1.5, 1.4, 1.0}},
                    {"up", {0, 1, 0}}};
    if (std::string(projection) == "perspective")
      js["camera"]["fov"] = 35;
    else
      js["camera"]["height"] = 3.0;
    const auto s = build(js, dir);
    const PropertyImage img = renderProperties(*s);
    const Camera camera(s->view.camera, img.width, img.height);
    const int checked = test::expectImageMatchesLinearTruth(
        img, camera, Vec3d(0, 0, 0), boxHi, field, lo, hi, 1.5, 2.0, 2e-6, 2e-5, projection);
    EXPECT_GT(checked, 40) << projection;
  }
}

TEST_F(LinearFieldTest, PhaseFunctionOfAConstantGradient) {
  // ∇ρ is constant, so j is constant and I = j A / τ exactly.
  const Vec3d light = Vec3d(0.3, 0.2, -0.1) / std::sqrt(0.14);  // along ∇ρ
  const Vec3d gradRho = field.g / (hi - lo);
  for (const char* mode : {"paper", "shaded"}) {
    json js = scene(1.0);
    js["lights"] = {{{"direction", {light[0], light[1], light[2]}}, {"weight", 0.8}}};
    js["model"]["phase"] = mode;
    js["model"]["ambient"] = 0.25;
    const auto s = build(js, dir);
    const Vec3d o(1.3, 1.1, 9), d(0, 0, -1);
    const PropertySet p = traceRay(*s, WorldRay(o, d));
    const double j = std::string(mode) == "paper" ? 0.8 * gradRho.dot(light) : 0.25 + 0.8;
    EXPECT_NEAR(p.I, j * p.A / 1.5, 1e-6 * p.I) << mode;  // float32 samples
  }
}

TEST(Render, NonFiniteSamplesNeverReachTheImage) {
  TempDir dir;
  test::writeRawFloat(dir.file("n.raw"), 6, 6, 6, [](int i, int j, int k) {
    if (i == 2 && j == 2) return k % 2 ? double(NAN) : double(INFINITY);
    if (i == 3 && j == 3) return -double(INFINITY);
    return 0.1 * (i + j + k);
  });
  json s = rawScene("n.raw", 6, 6, 6, 1.0);
  s["lights"] = {{{"direction", {0, 0, 1}}}};
  const auto scene = build(s, dir);
  const PropertyImage img = renderProperties(*scene);
  int covered = 0;
  for (std::size_t i = 0; i < img.pixelCount(); ++i) {
    for (float v : {img.M[i], img.D[i], img.I[i], img.C[i], img.A[i]})
      ASSERT_TRUE(std::isfinite(v));
    covered += img.A[i] > 0;
  }
  EXPECT_GT(covered, 10);
  EXPECT_DOUBLE_EQ(scene->view.normalization.lo, 0.0);  // the finite extremes of the data
  EXPECT_NEAR(scene->view.normalization.hi(), 1.5, 1e-6);
}

TEST(Render, UnitFitScalesTheLongestSideToOne) {
  TempDir dir;
  test::writeRawFloat(dir.file("c.raw"), 9, 5, 3, [](int, int, int) { return 0.5; });
  json s = rawScene("c.raw", 9, 5, 3, {1.0, 1.0, 1.0});
  s["fit"] = "unit";
  s["field"]["range"] = {0, 1};
  const auto scene = build(s, dir);
  // The extent 8×4×2 becomes [−0.5,0.5]×[−0.25,0.25]×[−0.125,0.125].
  const PropertySet p = traceRay(*scene, WorldRay(Vec3d(0.1, 0.2, 3), Vec3d(0, 0, -1)));
  EXPECT_NEAR(p.A, 1 - std::exp(-1.5 * 0.25 * 0.25), 1e-7);
  EXPECT_NEAR(p.C, 3, 1e-7);
  EXPECT_EQ(traceRay(*scene, WorldRay(Vec3d(0.1, 0.26, 3), Vec3d(0, 0, -1))).A, 0);
  // The default camera frames the extent: the centre pixel sees it.
  const PropertyImage img = renderProperties(*scene);
  EXPECT_GT(img.A[std::size_t(img.height / 2) * img.width + img.width / 2], 0);
}

/// A sparse VDB of a few smooth blobs far apart, written by the test.
std::string writeSparseVdb(const TempDir& dir) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(0.1));
  auto acc = grid->getAccessor();
  const openvdb::Vec3d centres[] = {{5, 5, 5}, {60, 12, 30}, {20, 70, 50}};
  for (const auto& c : centres)
    for (int k = -4; k <= 4; ++k)
      for (int j = -4; j <= 4; ++j)
        for (int i = -4; i <= 4; ++i) {
          const double r2 = i * i + j * j + k * k;
          if (r2 > 16) continue;
          acc.setValue(openvdb::Coord(int(c.x()) + i, int(c.y()) + j, int(c.z()) + k),
                       float(std::exp(-r2 / 8)));
        }
  const std::string path = dir.file("sparse.vdb");
  openvdb::io::File(path).write({grid});
  return path;
}

TEST(Render, HddaSkippingMatchesBruteForceMarching) {
  TempDir dir;
  writeSparseVdb(dir);
  json s{{"field", {{"type", "vdb"}, {"file", "sparse.vdb"}}},
         {"image", {{"width", 48}, {"height", 48}}},
         {"camera", {{"eye", {0.9, 0.7, 1.6}}, {"target", {0, 0, 0}}, {"fov", 45}}},
         {"model", {{"tau", 4}, {"gamma", 1.5}, {"step", 0.2}}}};
  for (const char* storage : {"sparse", "dense"}) {
    s["field"]["storage"] = storage;
    const auto skipping = build(s, dir);
    const auto brute = build(s, dir);
    // The test turns HDDA off in its own private load (loaded data is otherwise immutable).
    std::visit(
        [&](auto& f) {
          if constexpr (std::is_same_v<std::decay_t<decltype(f)>, GridField> ||
                        std::is_same_v<std::decay_t<decltype(f)>, SparseGridField>) {
            ASSERT_TRUE(f.activeSpans);
            f.activeSpans.reset();
          } else {
            FAIL() << "not a grid";
          }
        },
        const_cast<Field&>(brute->data->field));
    const PropertyImage a = renderProperties(*skipping), b = renderProperties(*brute);
    int hits = 0;
    for (std::size_t i = 0; i < a.pixelCount(); ++i) {
      EXPECT_NEAR(a.A[i], b.A[i], 1e-4 * (1e-3 + b.A[i])) << i;
      EXPECT_NEAR(a.M[i], b.M[i], 1e-6) << i;
      EXPECT_NEAR(a.D[i], b.D[i], 1e-5) << i;
      EXPECT_NEAR(a.C[i], b.C[i], 1e-4 * (1e-3 + b.C[i])) << i;
      hits += a.M[i] > 0.1;
    }
    EXPECT_GT(hits, 15);
  }
}

TEST(Render, BitIdenticalForAnyThreadCount) {
  TempDir dir;
  writeSparseVdb(dir);
  json s{{"field", {{"type", "vdb"}, {"file", "sparse.vdb"}}},
         {"image", {{"width", 64}, {"height", 40}}},
         {"lights", {{{"direction", {0, 1, 1}}}}},
         {"model", {{"tau", 2}, {"gamma", 3}}}};
  const auto scene = build(s, dir);
  PropertyImage one, many;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = renderProperties(*scene);
  }
  many = renderProperties(*scene);
  for (auto [x, y] : {std::pair{&one.M, &many.M},
                      {&one.D, &many.D},
                      {&one.I, &many.I},
                      {&one.C, &many.C},
                      {&one.A, &many.A}})
    EXPECT_EQ(std::memcmp(x->data(), y->data(), x->size() * sizeof(float)), 0);
}

TEST(Render, ChargesPeakAtTheChargeAndStayFinite) {
  TempDir dir;
  json s{{"field",
          {{"type", "charges"},
           {"charges", {{{"position", {0, 0, 0}}, {"charge", 1}}}},
           {"box", {{-1, -1, -1}, {1, 1, 1}}},
           {"range", {0, 10}}}},
         {"fit", "none"},
         {"camera", {{"projection", "orthographic"}, {"eye", {0, 0, 5}}, {"height", 2.5}}},
         {"image", {{"width", 33}, {"height", 33}}}};
  const auto scene = build(s, dir);
  const PropertyImage img = renderProperties(*scene);
  for (std::size_t i = 0; i < img.pixelCount(); ++i) {
    ASSERT_TRUE(std::isfinite(img.A[i]) && std::isfinite(img.I[i]) && std::isfinite(img.C[i]));
  }
  // Centre pixel: the ray passes the charge, ρ saturates at 1 first near it, and by symmetry
  // the centroid is the charge's depth t = 5.
  const std::size_t centre = 16 * 33 + 16;
  EXPECT_EQ(img.M[centre], 1);
  EXPECT_NEAR(img.C[centre], 5, 1e-4);
  EXPECT_LT(img.D[centre], 5);
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

// Every bundled scene parses, and renders at 24×24 to an image that is neither black nor
// blank (those whose data sets are absent are skipped).
TEST(BundledScenes, EveryScenePassesAndShowsSomething) {
  int rendered = 0;
  for (const auto& entry :
       test::fs::directory_iterator(test::fs::path(FIELDRAY_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    const std::string file = entry.path().string();
    json scene = readJsonFile(file);
    applyOverride(scene, "image.width=24");
    applyOverride(scene, "image.height=24");
    const SceneDesc desc = parseScene(scene, file);
    // Without ../shared/data beside the checkout, scenes of its files (fields or bounding
    // meshes) are skipped; the analytic ones still render.
    if (!desc.field.file.empty() && !test::fs::exists(desc.field.file)) continue;
    if (std::any_of(desc.bounds.begin(), desc.bounds.end(),
                    [](const BoundDesc& b) { return !test::fs::exists(b.file); }))
      continue;
    const auto built = buildScene(desc);
    const RenderedImage image = renderImage(*built->data, built->view);
    const auto [lo, hi] = std::minmax_element(image.rgb.begin(), image.rgb.end());
    EXPECT_GT(*hi - *lo, 0.2f) << file;
    ++rendered;
  }
  const bool haveData =
      test::fs::exists(test::fs::path(FIELDRAY_SOURCE_DIR) / ".." / "shared" / "data");
  // Without ../shared/data only the analytic scene without a bounding mesh (two-charges); the
  // fire renders once scenes/fire/make_fire.py and convert have made its VDB.
  EXPECT_GE(rendered, haveData ? 18 : 1);
}

}  // namespace
}  // namespace fieldray
