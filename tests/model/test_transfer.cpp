// Transfer functions (field.transfer) and the range's clamp: ρ(v) is piecewise linear, so on
// a linear field the renderer splits every segment where v crosses a knot and stays exact at
// any step. Truth: the closed forms of piecewise-linear ρ over the split chord (test_truth.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "fem_util.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"
#include "test_truth.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using Knots = std::vector<std::pair<double, double>>;

/// ρ of the knots (constant beyond the ends), written independently of Normalization.
double knotDensity(const Knots& knots, double v) {
  if (v <= knots.front().first) return knots.front().second;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k)
    if (v < knots[k + 1].first) {
      const double f = (v - knots[k].first) / (knots[k + 1].first - knots[k].first);
      return knots[k].second + f * (knots[k + 1].second - knots[k].second);
    }
  return knots.back().second;
}

/// The truth for a ray through a linear field over the chord [t0, t1]: split at the knots.
PropertySet transferTruth(const test::LinearField& f, const Knots& knots, const Vec3d& o,
                          const Vec3d& d, double t0, double t1, double tau, double gamma) {
  const double v0 = f(o), dv = f.g.dot(d);
  std::vector<double> ts = {t0, t1};
  for (const auto& knot : knots) {
    const double t = (knot.first - v0) / dv;
    if (t > t0 && t < t1) ts.push_back(t);
  }
  std::sort(ts.begin(), ts.end());
  Knots points;
  for (double t : ts) points.emplace_back(t, knotDensity(knots, v0 + dv * t));
  return test::piecewiseLinearTruth(points, tau, gamma);
}

void expectClose(const PropertySet& got, const PropertySet& want, double rel,
                 const std::string& what) {
  EXPECT_NEAR(got.Lambda, want.Lambda, rel * (1 + want.Lambda)) << what;
  EXPECT_NEAR(got.A, want.A, rel) << what;
  EXPECT_NEAR(got.I, want.I, rel) << what;
  EXPECT_NEAR(got.C, want.C, rel * (1 + std::abs(want.C))) << what;
  EXPECT_NEAR(got.M, want.M, rel) << what;
  EXPECT_NEAR(got.D, want.D, rel * (1 + want.D)) << what;
}

TEST(Normalization, TransferFunctionDensitySlopeAndBends) {
  const Normalization n = Normalization::transfer({{1, 0}, {2, 0.8}, {4, 0.2}, {5, 1}});
  EXPECT_EQ(n.lo, 1);
  EXPECT_EQ(n.hi(), 5);
  EXPECT_DOUBLE_EQ(n.density(0), 0);
  EXPECT_DOUBLE_EQ(n.density(1.5), 0.4);
  EXPECT_DOUBLE_EQ(n.density(3), 0.5);
  EXPECT_DOUBLE_EQ(n.density(9), 1);
  EXPECT_EQ(n.density(NAN), 0);
  EXPECT_DOUBLE_EQ(n.slope(3), -0.3);
  EXPECT_EQ(n.slope(6), 0);
  std::vector<double> bends;
  n.visit(
      [&](const auto& map) { map.forEachBend(4.5, 0.5, [&](double u) { bends.push_back(u); }); });
  EXPECT_EQ(bends, (std::vector<double>{4, 2, 1}));  // from va towards vb
  bends.clear();
  Normalization::over({2, 3}).visit(
      [&](const auto& map) { map.forEachBend(1, 5, [&](double u) { bends.push_back(u); }); });
  EXPECT_EQ(bends, (std::vector<double>{2, 3}));
}

class TransferGridTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::writeRawFloat(dir.file("lin.raw"), nx, ny, nz, [&](int i, int j, int k) {
      return field(Vec3d(i * h[0], j * h[1], k * h[2]));
    });
    boxHi = Vec3d((nx - 1) * h[0], (ny - 1) * h[1], (nz - 1) * h[2]);
    const double lo = field(Vec3d(0, 0, boxHi[2])), hi = field(Vec3d(boxHi[0], boxHi[1], 0));
    // Knots inside the data's range: a rise, a dip and a rise (bone/skin-like bumps).
    auto at = [&](double f) { return lo + f * (hi - lo); };
    knots = {{at(0.2), 0}, {at(0.35), 0.9}, {at(0.5), 0.15}, {at(0.8), 1}};
  }
  json scene(double step) const {
    return {{"field",
             {{"type", "raw"},
              {"file", "lin.raw"},
              {"dims", {nx, ny, nz}},
              {"dtype", "float32"},
              {"spacing", {h[0], h[1], h[2]}}}},
            {"fit", "none"},
            {"image", {{"width", 8}, {"height", 8}}},
            {"model", {{"tau", 1.5}, {"gamma", 2.0}, {"step", step}}}};
  }
  std::unique_ptr<Scene> build(double step, const json& fieldKeys) const {
    json s = scene(step);
    s["field"].merge_patch(fieldKeys);
    return buildScene(parseScene(s, dir.file("scene.json")));
  }

  test::TempDir dir;
  test::LinearField field;
  int nx = 7, ny = 5, nz = 6;
  Vec3d h{0.5, 0.7, 0.4}, boxHi;
  Knots knots;
};

TEST_F(TransferGridTest, ExactAtACoarseStepOnALinearGrid) {
  json transfer = json::array();
  for (const auto& [v, rho] : knots) transfer.push_back({v, rho});
  const Vec3d rays[][2] = {{Vec3d(1.3, 1.1, 9), Vec3d(0, 0, -1)},
                           {Vec3d(-2, -1.5, 6), Vec3d(0.8, 0.7, -1)},
                           {Vec3d(6, 5, -3), Vec3d(-4.5, -3.6, 4)},
                           {Vec3d(-4, 1.2, 0.8), Vec3d(1, 0.1, 0.05)}};
  for (double step : {0.3, 3.7, 50.0}) {
    const auto s = build(step, {{"transfer", transfer}});
    for (const auto& ray : rays) {
      Vec3d d = ray[1];
      d.normalize();
      double t0, t1;
      ASSERT_TRUE(test::chord(ray[0], d, Vec3d(0, 0, 0), boxHi, t0, t1));
      // Exact up to the float32 rounding of the stored samples.
      expectClose(traceRay(*s, WorldRay(ray[0], d)),
                  transferTruth(field, knots, ray[0], d, t0, t1, 1.5, 2.0), 2e-6,
                  "step " + std::to_string(step));
    }
  }
}

TEST_F(TransferGridTest, AClampedRangeIsSplitAtItsEndsToo) {
  // field.range narrower than the data: ρ bends at lo and hi, which the march now splits at.
  const double lo = knots[0].first, hi = knots[3].first;
  const auto s = build(50.0, {{"range", {lo, hi}}});
  Vec3d d(0.8, 0.7, -1);
  d.normalize();
  const Vec3d o(-2, -1.5, 6);
  double t0, t1;
  ASSERT_TRUE(test::chord(o, d, Vec3d(0, 0, 0), boxHi, t0, t1));
  expectClose(traceRay(*s, WorldRay(o, d)),
              transferTruth(field, {{lo, 0}, {hi, 1}}, o, d, t0, t1, 1.5, 2.0), 2e-6, "range");
}

TEST_F(TransferGridTest, BadTransferFunctionsNameTheirPath) {
  auto message = [&](const json& transfer) {
    json s = scene(1);
    s["field"]["transfer"] = transfer;
    try {
      parseScene(s, dir.file("scene.json"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({{0, 0}}).find("field.transfer: a transfer function needs at least two knots"),
            std::string::npos);
  EXPECT_NE(message({{0, 0}, {0, 1}}).find("field.transfer[1]: knot values must increase"),
            std::string::npos);
  EXPECT_NE(message({{0, 0}, {1, 2}}).find("density must lie in [0, 1]"), std::string::npos);
  json both = scene(1);
  both["field"]["range"] = {0, 1};
  both["field"]["transfer"] = {{0, 0}, {1, 1}};
  EXPECT_THROW(parseScene(both, dir.file("scene.json")), InputError);
}

TEST(TransferMesh, ExactPerTetWithKnotsInsideTets) {
  // v = x on one Kuhn cube: every knot falls inside tets, never at a node.
  test::TempDir dir;
  const test::FemMesh m =
      test::kuhnMesh({1, 1, 1}, 1, Vec3d(0, 0, 0), [](const Vec3d& p) { return p.x(); });
  test::writeText(dir.file("m.vtk"), test::legacyVtk(m, false));
  const Knots knots = {{0.1, 0}, {0.3, 1}, {0.55, 0.25}, {0.9, 0.6}};
  json transfer = json::array();
  for (const auto& [v, rho] : knots) transfer.push_back({v, rho});
  const json s = {{"field", {{"type", "mesh"}, {"file", "m.vtk"}, {"transfer", transfer}}},
                  {"fit", "none"},
                  {"image", {{"width", 8}, {"height", 8}}},
                  {"model", {{"tau", 1.5}, {"gamma", 2.0}}}};
  const auto scene = buildScene(parseScene(s, dir.file("scene.json")));
  test::LinearField f;
  f.g = Vec3d(1, 0, 0);
  f.v0 = 0;
  for (Vec3d d : {Vec3d(1, 0, 0), Vec3d(1, 0.3, 0.2), Vec3d(-1, 0.2, -0.4)}) {
    d.normalize();
    const Vec3d o = Vec3d(0.5, 0.45, 0.55) - d * 2;
    double t0, t1;
    ASSERT_TRUE(test::chord(o, d, Vec3d(0, 0, 0), Vec3d(1, 1, 1), t0, t1));
    expectClose(traceRay(*scene, WorldRay(o, d)), transferTruth(f, knots, o, d, t0, t1, 1.5, 2.0),
                1e-9, "mesh");
  }
}

}  // namespace
}  // namespace fieldray
