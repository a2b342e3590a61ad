// Attributes (docs/design.md §1b) against independent truths: a.peak is the attribute at
// o + D·d exactly where the attribute is linear; a.mean matches a brute-force quadrature of
// its definition, written here from the samples the test wrote, and converges as the step
// shrinks; M, D, I, C, A are bit-identical with and without attributes; bad attributes are
// refused naming their JSON path.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>

#include "fem_util.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/camera.h"
#include "fieldray/trace/render.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using test::TempDir;

constexpr int kN = 16;  // samples per axis of the test lattices (spacing 1, origin 0)

double densityAt(int i, int j, int k) {  // in [0, 1], peaked off the lattice's centre
  const double x = i - 6.3, y = j - 8.6, z = k - 7.2;
  return std::exp(-(x * x + 0.7 * y * y + 1.3 * z * z) / 18);
}
double linearAttribute(double x, double y, double z) { return 7 + 3 * x - 2 * y + 0.5 * z; }
double curvedAttribute(int i, int j, int k) {
  return 2 + std::sin(0.45 * i) * std::cos(0.3 * j) + 0.02 * k * k;
}

json latticeBlock(const std::string& file) {
  return {{"type", "raw"}, {"file", file}, {"dims", {kN, kN, kN}}, {"dtype", "float32"}};
}

/// A density and an attribute written into dir, seen with `fit: none` (world = data units).
json attributeScene(TempDir& dir, const std::function<double(int, int, int)>& attribute) {
  test::writeRawFloat(dir.file("rho.raw"), kN, kN, kN, densityAt);
  test::writeRawFloat(dir.file("f.raw"), kN, kN, kN, attribute);
  json field = latticeBlock("rho.raw");
  field["range"] = {0, 1};
  field["attributes"] = {{"f", latticeBlock("f.raw")}};
  return {{"field", field},
          {"fit", "none"},
          {"camera", {{"eye", {31, 27, 36}}, {"target", {7.5, 7.5, 7.5}}, {"fov", 30}}},
          {"image", {{"width", 40}, {"height", 32}}},
          {"model", {{"tau", 2.0}, {"gamma", 1.5}}}};
}

struct Rendered {
  std::shared_ptr<const SceneData> data;
  View view;
  RenderedImage image;
};
Rendered render(const json& scene, const std::string& file) {
  const SceneDesc desc = parseScene(scene, file);
  Rendered r;
  r.data = loadSceneData(desc);
  r.view = makeView(*r.data, desc);
  r.image = renderImage(*r.data, r.view);
  return r;
}

TEST(Attributes, PeakIsTheAttributeWhereTheDensityPeaksExactlyWhereItIsLinear) {
  TempDir dir;
  const json scene =
      attributeScene(dir, [](int i, int j, int k) { return linearAttribute(i, j, k); });
  const Rendered r = render(scene, dir.file("scene.json"));
  const auto &M = r.image.channel("M"), &D = r.image.channel("D"),
             &peak = r.image.channel("f.peak");
  const Camera camera(r.view.camera, r.view.image.width, r.view.image.height);
  int checked = 0;
  for (int y = 0; y < r.view.image.height; ++y)
    for (int x = 0; x < r.view.image.width; ++x) {
      const std::size_t i = std::size_t(y) * r.view.image.width + x;
      if (M[i] == 0) {
        EXPECT_EQ(peak[i], 0) << "a.peak is 0 where M = 0";
        continue;
      }
      const WorldRay ray = camera.pixelRay(x, y);
      const Vec3d p = ray.eye() + ray.dir() * double(D[i]);
      const double truth = linearAttribute(p.x(), p.y(), p.z());
      // D is stored as a float: ~6e-8 · D · |∇f| of rounding.
      EXPECT_NEAR(peak[i], truth, 2e-6 * std::abs(truth) + 2e-5 * (1 + D[i])) << x << ", " << y;
      ++checked;
    }
  EXPECT_GT(checked, 400);
}

/// Trilinear interpolation of the test's own samples (clamped to the lattice).
double trilinear(const std::function<double(int, int, int)>& f, const Vec3d& p) {
  double x[3];
  int i0[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(p[a], 0.0, double(kN - 1));
    i0[a] = std::min(int(c), kN - 2);
    x[a] = c - i0[a];
  }
  double sum = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1;
    int at[3];
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      at[a] = i0[a] + bit;
      w *= bit ? x[a] : 1 - x[a];
    }
    sum += w * f(at[0], at[1], at[2]);
  }
  return sum;
}

/// a.mean of one ray by its definition, ∫ w f / ∫ w with w = e^(−τΛ(t)) ρ^γ, by the midpoint
/// rule on a million pieces of the ray's stretch inside the lattice's box.
double meanByQuadrature(const WorldRay& ray, double tau, double gamma,
                        const std::function<double(int, int, int)>& attribute) {
  double t0 = -HUGE_VAL, t1 = HUGE_VAL;
  for (int a = 0; a < 3; ++a) {
    const double ta = (0 - ray.eye()[a]) / ray.dir()[a],
                 tb = (kN - 1 - ray.eye()[a]) / ray.dir()[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  const int n = 1000000;
  const double h = (t1 - t0) / n;
  double lambda = 0, weighted = 0, weight = 0;
  for (int s = 0; s < n; ++s) {
    const Vec3d p = ray.eye() + ray.dir() * (t0 + (s + 0.5) * h);
    const double rhoG = std::pow(trilinear(densityAt, p), gamma);
    // Λ at the midpoint: the pieces before plus half of this one.
    const double w = std::exp(-tau * (lambda + 0.5 * h * rhoG)) * rhoG;
    weighted += w * trilinear(attribute, p) * h;
    weight += w * h;
    lambda += h * rhoG;
  }
  return weighted / weight;
}

TEST(Attributes, MeanMatchesQuadratureOfItsDefinitionAndConvergesWithTheStep) {
  TempDir dir;
  json scene = attributeScene(dir, curvedAttribute);
  scene["image"] = {{"width", 1}, {"height", 1}};  // the one ray eye → target
  scene["camera"] = {{"eye", {29.5, 19.3, 33.1}}, {"target", {7.1, 8.2, 6.9}}, {"fov", 10}};
  const Rendered r = render(scene, dir.file("scene.json"));
  const WorldRay ray = Camera(r.view.camera, 1, 1).pixelRay(0, 0);
  const double truth = meanByQuadrature(ray, 2.0, 1.5, curvedAttribute);
  double previous = HUGE_VAL;
  for (double step : {0.5, 0.25, 0.125, 0.0625}) {
    scene["model"]["step"] = step;
    const double mean = render(scene, dir.file("scene.json")).image.channel("f.mean")[0];
    const double error = std::abs(mean - truth) / std::abs(truth);
    std::printf("[ a.mean   ] step %.4f: %.7f against %.7f, relative error %.2e\n", step, mean,
                truth, error);
    if (step == 0.5) {
      EXPECT_LT(error, 1e-3) << "at the default step";
    }
    EXPECT_LT(error, previous) << "converges as the step shrinks";
    previous = std::max(error, 2e-7);  // float storage of the channel
  }
}

TEST(Attributes, MeanOfAConstantAttributeIsThatConstant) {
  TempDir dir;
  const json scene = attributeScene(dir, [](int, int, int) { return 273.15; });
  const Rendered r = render(scene, dir.file("scene.json"));
  const auto &A = r.image.channel("A"), &mean = r.image.channel("f.mean");
  for (std::size_t i = 0; i < A.size(); ++i)
    if (A[i] > 0) {
      EXPECT_NEAR(mean[i], 273.15, 273.15 * 1e-6);
    }
}

/// Every property channel of `a` equals `b`'s, bit for bit.
void expectSameProperties(const RenderedImage& a, const RenderedImage& b, const std::string& what) {
  for (const char* name : kPropertyChannels)
    EXPECT_EQ(a.channel(name), b.channel(name)) << name << ", " << what;
}

TEST(Attributes, LeaveEveryPropertyOfTheDensityBitIdentical) {
  TempDir dir;
  const json with = attributeScene(dir, curvedAttribute);
  json without = with;
  without["field"].erase("attributes");
  expectSameProperties(render(with, dir.file("s.json")).image,
                       render(without, dir.file("s.json")).image, "grid");
  json litWith = with, litWithout = without;  // the phase function's path
  litWith["lights"] = litWithout["lights"] = json::array({{{"direction", {0.3, 0.5, 0.8}}}});
  expectSameProperties(render(litWith, dir.file("s.json")).image,
                       render(litWithout, dir.file("s.json")).image, "lit grid");
  // A tet mesh (the exact path) with an attribute on a lattice of its own.
  const test::FemMesh mesh = test::kuhnMesh({4, 3, 3}, 3.0, Vec3d(1, 2, 1), [](const Vec3d& x) {
    return 1 + 0.2 * x[0] - 0.1 * x[1] + 0.01 * x[2] * x[2];
  });
  test::writeText(dir.file("m.vtk"), test::legacyVtk(mesh, false));
  json meshWith = with;
  meshWith["field"] = {
      {"type", "mesh"}, {"file", "m.vtk"}, {"attributes", {{"f", latticeBlock("f.raw")}}}};
  json meshWithout = meshWith;
  meshWithout["field"].erase("attributes");
  const Rendered m = render(meshWith, dir.file("s.json"));
  expectSameProperties(m.image, render(meshWithout, dir.file("s.json")).image, "mesh");
  // … and its a.peak is still the attribute at the peak.
  const auto &M = m.image.channel("M"), &D = m.image.channel("D"),
             &peak = m.image.channel("f.peak");
  const Camera camera(m.view.camera, m.view.image.width, m.view.image.height);
  for (std::size_t i = 0; i < M.size(); ++i) {
    if (M[i] == 0) continue;
    const WorldRay ray = camera.pixelRay(int(i % m.view.image.width), int(i / m.view.image.width));
    const double truth = trilinear(curvedAttribute, ray.eye() + ray.dir() * double(D[i]));
    EXPECT_NEAR(peak[i], truth, 1e-4) << i;
  }
}

TEST(Attributes, ColourMapsAnAttributeAndTheBlackbodyMapIsAKelvinScale) {
  TempDir dir;
  json scene = attributeScene(dir, [](int i, int, int) { return 1000 + 600 * i; });
  scene["color"] = {{"hue", {{"property", "f.peak"}, {"range", {1000, 10000}}}},
                    {"saturation", 1},
                    {"value", 1},
                    {"map", "blackbody"}};
  const Rendered r = render(scene, dir.file("scene.json"));
  const auto &M = r.image.channel("M"), &peak = r.image.channel("f.peak");
  for (std::size_t i = 0; i < M.size(); ++i) {
    if (M[i] == 0) continue;
    const float* rgb = &r.image.rgb[3 * i];
    // Below ~6500 K a black body is red-dominated, above it blue-dominated.
    if (peak[i] < 5000) {
      EXPECT_GT(rgb[0], rgb[2]) << peak[i];
    }
    if (peak[i] > 8000) {
      EXPECT_GT(rgb[2], rgb[0]) << peak[i];
    }
  }
}

TEST(Attributes, BadAttributesAreRefusedNamingTheirPath) {
  TempDir dir;
  json scene = attributeScene(dir, curvedAttribute);
  auto rejected = [&](const json& s, const std::vector<std::string>& mentions) {
    test::writeText(dir.file("bad.json"), s.dump());
    test::expectRejected("render " + dir.file("bad.json") + " -q -o " + dir.file("o.exr"),
                         mentions);
  };
  // A lattice that does not cover the field's extent.
  test::writeRawFloat(dir.file("small.raw"), 8, 8, 8, curvedAttribute);
  json small = scene;
  small["field"]["attributes"]["f"] = latticeBlock("small.raw");
  small["field"]["attributes"]["f"]["dims"] = {8, 8, 8};
  rejected(small, {"field.attributes.f", "does not cover"});
  // "grid" on a field that is no VDB; a missing file; a bad name; a colour without it.
  json grid = scene;
  grid["field"]["attributes"]["f"] = {{"grid", "temperature"}};
  rejected(grid, {"field.attributes.f.grid", "not a VDB"});
  json missing = scene;
  missing["field"]["attributes"]["f"]["file"] = "nothing.raw";
  rejected(missing, {"nothing.raw", "field.attributes.f"});
  json badName = scene;
  badName["field"]["attributes"] = {{"a.b", latticeBlock("f.raw")}};
  rejected(badName, {"field.attributes.a.b", "name"});
  json ranged = scene;
  ranged["field"]["attributes"]["f"]["range"] = {0, 1};
  rejected(ranged, {"field.attributes.f", "raw values"});
  json colour = scene;
  colour["color"] = {{"hue", "g.peak"}};
  rejected(colour, {"color.hue", "g.peak", "f.peak"});
  json which = scene;
  which["color"] = {{"hue", "f.max"}};
  rejected(which, {"color.hue", "f.max"});
  // A mesh array of the wrong length (a field array of the file with 3 values for 27 nodes)
  // is no array of the nodes.
  const test::FemMesh mesh =
      test::kuhnMesh({2, 2, 2}, 1.0, Vec3d(0, 0, 0), [](const Vec3d& x) { return x[0]; });
  std::string vtk = test::legacyVtk(mesh, false);
  vtk += "FIELD FieldData 1\nT 1 3 float\n1 2 3\n";
  test::writeText(dir.file("m.vtk"), vtk);
  json shortArray = {
      {"field", {{"type", "mesh"}, {"file", "m.vtk"}, {"attributes", {{"T", {{"array", "T"}}}}}}}};
  rejected(shortArray, {"m.vtk", "field.attributes.T.array", "no array named \"T\""});
}

}  // namespace
}  // namespace fieldray
