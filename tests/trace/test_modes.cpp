// The paper's other models and extensions against closed forms.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>

#include "fieldray/color/colorize.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/scene/animation.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/camera.h"
#include "fieldray/trace/film.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using test::TempDir;

/// v = |p − c| sampled on a 33³ grid of spacing 1/16 over [0, 2]³ (fit none), c = (1, 1, 1).
json distanceScene(const TempDir& dir) {
  test::writeRawFloat(dir.file("d.raw"), 33, 33, 33, [](int i, int j, int k) {
    return Vec3d(i / 16.0 - 1, j / 16.0 - 1, k / 16.0 - 1).length();
  });
  return json{
      {"field",
       {{"type", "raw"},
        {"file", "d.raw"},
        {"dims", {33, 33, 33}},
        {"dtype", "float32"},
        {"spacing", 1.0 / 16}}},
      {"fit", "none"},
      {"camera",
       {{"projection", "orthographic"}, {"eye", {1, 1, 6}}, {"target", {1, 1, 1}}, {"height", 2}}},
      {"image", {{"width", 32}, {"height", 32}}},
      {"model", {{"tau", 1}, {"gamma", 1}, {"step", 0.5}}}};
}

std::unique_ptr<Scene> build(const json& s, const TempDir& dir) {
  return buildScene(parseScene(s, dir.file("scene.json")));
}

Vec3d pixelPoint(int x, int y) { return Vec3d(1 - 1 + (x + 0.5) / 16, 1 + 1 - (y + 0.5) / 16, 6); }

TEST(Film, ChannelsAddedTogetherKeepTheirOrderAndFillsAndRefuseARepeat) {
  Film film(300, 200);  // 240 kB a channel: more than a page, filled on several threads
  film.add("first");
  film.add({{"M", 0.f}, {"surface.W", 1.f}, {"D", -2.5f}});
  EXPECT_EQ(film.names(), (std::vector<std::string>{"first", "M", "surface.W", "D"}));
  for (const auto& [name, fill] :
       std::vector<std::pair<std::string, float>>{{"M", 0.f}, {"surface.W", 1.f}, {"D", -2.5f}}) {
    ASSERT_EQ(film[name].size(), 300u * 200u) << name;
    EXPECT_EQ(std::count(film[name].begin(), film[name].end(), fill), 300 * 200) << name;
  }
  EXPECT_THROW(film.add({{"x", 0.f}, {"M", 0.f}}), std::logic_error);
  EXPECT_THROW(film.add({{"y", 0.f}, {"y", 0.f}}), std::logic_error);
  EXPECT_EQ(film.names().size(), 4u) << "a refused batch adds nothing";
}

TEST(Threshold, DistanceFieldGivesTheSphere) {
  TempDir dir;
  json s = distanceScene(dir);
  s["mode"] = "threshold";
  s["threshold"] = {{"value", 0.6}};
  const Film img = renderFilm(*build(s, dir));
  int hits = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const std::size_t i = std::size_t(y) * 32 + x;
      const Vec3d p = pixelPoint(x, y);
      const double r2 = (p.x() - 1) * (p.x() - 1) + (p.y() - 1) * (p.y() - 1);
      if (std::abs(std::sqrt(r2) - 0.6) < 0.03) continue;  // the silhouette's edge, within a cell
      const bool inside = r2 < 0.36;
      ASSERT_EQ(img["A"][i], inside ? 1.0f : 0.0f) << x << "," << y;
      if (!inside) continue;
      ++hits;
      // Z: the sphere's entry, 6 − (1 + sqrt(0.36 − r²)). The trilinear |p| overestimates
      // |p| by O(h²) (≲ 3e-3 here), which moves Z by that over the cosine of the incidence.
      const double z = std::sqrt(0.36 - r2);
      EXPECT_NEAR(img["Z"][i], 5 - z, 3e-3 / std::max(z / 0.6, 0.25)) << x << "," << y;
      const Vec3d radial = Vec3d(p.x() - 1, p.y() - 1, z) / 0.6;
      EXPECT_GT(radial.dot(Vec3d(img["N.x"][i], img["N.y"][i], img["N.z"][i])), 0.995);
    }
  EXPECT_GT(hits, 250);
}

TEST(Threshold, ExactRootOnALinearField) {
  TempDir dir;
  test::writeRawFloat(dir.file("l.raw"), 5, 5, 5,
                      [](int i, int j, int k) { return 0.1 * i + 0.05 * j + 0.2 * k; });
  json s{
      {"field", {{"type", "raw"}, {"file", "l.raw"}, {"dims", {5, 5, 5}}, {"dtype", "float32"}}},
      {"fit", "none"},
      {"mode", "threshold"},
      {"threshold", {{"value", 0.5}}},
      {"model", {{"step", 7}}},  // far coarser than the grid: the root is still exact
      {"camera",
       {{"projection", "orthographic"}, {"eye", {2, 2, 10}}, {"target", {2, 2, 0}}, {"height", 1}}},
      {"image", {{"width", 3}, {"height", 3}}}};
  const Film img = renderFilm(*build(s, dir));
  // Centre ray x = y = 2: v = 0.3 + 0.2 z = 0.5 at z = 1, so Z = 9; the normal is ∇v, flipped to
  // face the eye.
  EXPECT_NEAR(img["Z"][4], 9, 1e-6);
  EXPECT_NEAR(img["N.z"][4], 0.2 / std::sqrt(0.01 + 0.0025 + 0.04), 1e-5);
}

TEST(Threshold, AWindowFindsBothFaces) {
  TempDir dir;
  json s = distanceScene(dir);
  s["mode"] = "threshold";
  // Inside [0.3, 5] starts at the extent: the first crossing is the inner face (v = 0.3) …
  s["threshold"] = {{"window", {0.3, 5}}};
  const Film inner = renderFilm(*build(s, dir));
  // (trilinear |p| overestimates by O(h²/r): the inner sphere's error is twice the outer's)
  EXPECT_NEAR(inner["Z"][16 * 32 + 16], 5 - std::sqrt(0.09 - 2 * std::pow(1 / 32.0, 2)), 6e-3);
  // … while [0, 0.6] starts outside: the first crossing is the outer face (v = 0.6).
  s["threshold"] = {{"window", {0, 0.6}}};
  const Film outer = renderFilm(*build(s, dir));
  EXPECT_NEAR(outer["Z"][16 * 32 + 16], 5 - std::sqrt(0.36 - 2 * std::pow(1 / 32.0, 2)), 3e-3);
  EXPECT_LT(outer["Z"][16 * 32 + 16], inner["Z"][16 * 32 + 16]);  // different faces
}

TEST(Slice, ValueEqualsTheLinearFieldAtThePlane) {
  TempDir dir;
  auto f = [](const Vec3d& p) { return 0.5 + 0.3 * p.x() - 0.2 * p.y() + 0.1 * p.z(); };
  test::writeRawFloat(dir.file("l.raw"), 9, 9, 9,
                      [&](int i, int j, int k) { return f(Vec3d(i, j, k) * 0.25); });
  json s{
      {"field",
       {{"type", "raw"},
        {"file", "l.raw"},
        {"dims", {9, 9, 9}},
        {"dtype", "float32"},
        {"spacing", 0.25}}},
      {"fit", "none"},
      {"mode", "slice"},
      {"slices",
       {{{"point", {1, 1, 0.7}}, {"normal", {0.2, 0.1, 1}}}, {{"axis", "x"}, {"at", 0.25}}}},
      {"camera",
       {{"projection", "perspective"}, {"eye", {3.5, 2.5, 5}}, {"target", {1, 1, 1}}, {"fov", 35}}},
      {"image", {{"width", 20}, {"height", 20}}}};
  const auto scene = build(s, dir);
  const Film img = renderFilm(*scene);
  const Camera camera(scene->view.camera, 20, 20);
  int hits = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      const std::size_t i = std::size_t(y) * 20 + x;
      if (img["slice.A"][i] == 0) continue;
      ++hits;
      const Vec3d p = camera.pixelRay(x, y)(img["slice.Z"][i]);
      Vec3d n(0.2, 0.1, 1);
      n.normalize();
      const bool onPlane =
          std::abs((p - Vec3d(1, 1, 0.7)).dot(n)) < 1e-6 || std::abs(p.x() - 0.5) < 1e-6;
      EXPECT_TRUE(onPlane) << x << "," << y;
      EXPECT_NEAR(img["slice.V"][i], f(p), 1e-6);
    }
  EXPECT_GT(hits, 100);
}

// A legend in every mode (docs/design.md §3): rows below the data, never over it, ticks at
// round values of what the mode's colour shows, a bar whose ends are the mode's end colours.
TEST(Legend, EveryModeDrawsItsScaleBelowTheData) {
  TempDir dir;
  const int w = 240, h = 32, rows = legendRows(w, h);  // wide enough for every label
  // The bar's pixel at f on its middle row (drawLegendStrip's layout: x from w/10 to w − w/10).
  const auto bar = [&](const RenderedImage& img, double f) {
    const int x0 = w / 10, x1 = w - w / 10;
    const int x = x0 + int(std::lround(f * (x1 - x0 - 1))), y = h + rows / 8 + rows / 8;
    const float* p = &img.rgb[3 * (std::size_t(y) * w + x)];
    return Vec3d(p[0], p[1], p[2]);
  };
  struct Case {
    std::string name;
    json keys;
    std::string ticks;
    Vec3d lowEnd, highEnd;  // the bar at f = 0 and f = 1 (NaN: no bar)
  };
  const double nan = std::nan("");
  const Case cases[] = {
      // Planes by hue over the slice range 0.5 … 2: blue (240°) to red (0°), ticks 0.5 … 2.
      {"slice",
       {{"mode", "slice"},
        {"slices",
         {{"planes", {{{"axis", "z"}, {"at", 0.5}}}}, {"color", "hue"}, {"range", {0.5, 2}}}}},
       "[0.5, 1, 1.5, 2]",
       Vec3d(0, 0, 1),
       Vec3d(1, 0, 0)},
      {"slice, grey",
       {{"mode", "slice"},
        {"slices", {{"planes", {{{"axis", "z"}, {"at", 0.5}}}}, {"range", {0, 3}}}}},
       "[0, 1, 2, 3]",
       Vec3d(0, 0, 0),
       Vec3d(1, 1, 1)},
      // The x-ray's grey is the transmittance, 0 (black) to 1 (white).
      {"xray", {{"mode", "xray"}}, "[0, 0.5, 1]", Vec3d(0, 0, 0), Vec3d(1, 1, 1)},
      // A surface of one colour: the threshold is the caption, there are no ticks.
      {"threshold",
       {{"mode", "threshold"}, {"threshold", {{"value", 0.6}}}},
       "[]",
       Vec3d(nan, 0, 0),
       Vec3d(nan, 0, 0)},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    json s = distanceScene(dir);
    s["image"] = {{"width", w}, {"height", h}};
    s.update(c.keys);
    const auto plain = build(s, dir);
    s["color"] = {{"legend", true}};
    const auto legend = build(s, dir);
    const RenderedImage a = renderImage(*plain->data, plain->view);
    const RenderedImage b = renderImage(*legend->data, legend->view);
    ASSERT_EQ(a.rgb.size(), 3u * w * h);
    ASSERT_EQ(b.rgb.size(), 3u * w * (h + rows));
    EXPECT_TRUE(std::equal(a.rgb.begin(), a.rgb.end(), b.rgb.begin())) << "drawn over the data";
    for (const auto& channel : b.channels) EXPECT_EQ(channel.second.size(), std::size_t(w) * h);
    EXPECT_EQ(test::metadataValue(b.metadata, "fieldray:legend_ticks"), c.ticks);
    if (std::isnan(c.lowEnd.x())) continue;
    EXPECT_LT((bar(b, 0) - c.lowEnd).length(), 0.02) << bar(b, 0);
    EXPECT_LT((bar(b, 1) - c.highEnd).length(), 0.02) << bar(b, 1);
  }
}

TEST(Xray, ConstantFieldTransmittance) {
  TempDir dir;
  test::writeRawFloat(dir.file("c.raw"), 4, 4, 4, [](int, int, int) { return 0.5; });
  json s{{"field",
          {{"type", "raw"},
           {"file", "c.raw"},
           {"dims", {4, 4, 4}},
           {"dtype", "float32"},
           {"range", {0, 1}}}},
         {"fit", "none"},
         {"mode", "xray"},
         {"model", {{"tau", 2}, {"gamma", 3}}},
         {"camera",
          {{"projection", "orthographic"},
           {"eye", {1.5, 1.5, 9}},
           {"target", {1.5, 1.5, 0}},
           {"height", 2}}},
         {"image", {{"width", 4}, {"height", 4}}},
         {"output", "x.exr"}};
  test::writeText(dir.file("s.json"), s.dump());
  ASSERT_EQ(test::runFieldray("render " + dir.file("s.json") + " -q"), 0);
  auto in = OIIO::ImageInput::open(dir.file("x.exr"));
  ASSERT_TRUE(in);
  std::vector<float> px(in->spec().image_pixels() * in->spec().nchannels);
  in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, px.data());
  const int r = in->spec().channelindex("R"), a = in->spec().channelindex("A");
  const std::size_t centre = (1 * 4 + 1) * in->spec().nchannels;
  EXPECT_NEAR(px[centre + r], std::exp(-2 * 0.125 * 3), 1e-6);  // e^(−τ c^γ L), L = 3
  EXPECT_NEAR(px[centre + a], 1 - std::exp(-2 * 0.125 * 3), 1e-6);
}

TEST(Animation, FramesNamesAndOrbit) {
  EXPECT_EQ(frameFileName("out_####.png", 7, 36), "out_0007.png");
  EXPECT_EQ(frameFileName("dir/out.png", 12, 36), "dir/out_0012.png");
  EXPECT_EQ(frameFileName("f##.exr", 123, 200), "f123.exr");
  EXPECT_EQ(parseFrameRange("", 10).last, 9);
  EXPECT_EQ(parseFrameRange("3:5", 10).first, 3);
  EXPECT_EQ(parseFrameRange("4", 10).last, 4);
  EXPECT_THROW(parseFrameRange("8:12", 10), InputError);
  EXPECT_THROW(parseFrameRange("a", 10), InputError);

  json s = json::parse(R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}]},
    "camera": {"eye": [0, 0, 2], "target": [0, 0, 0]},
    "animation": {"frames": 4, "orbit": {"axis": [0, 1, 0], "degrees": 360},
                  "keys": {"model.tau": [[0, 1], [2, 3]], "camera.target": [[0, [0, 0, 0]], [3, [0, 0.3, 0]]]}}})");
  const SceneDesc desc = parseScene(s, "s.json");
  const SceneDesc f1 = frameScene(s, desc, 1);
  EXPECT_DOUBLE_EQ(f1.model.tau, 2);
  EXPECT_DOUBLE_EQ(frameScene(s, desc, 3).model.tau, 3);  // held after the last key
  EXPECT_NEAR(f1.camera.target.y(), 0.1, 1e-12);
  // Frame 1 of 4 orbits 90° about +y: the eye moves from +z to +x.
  const auto scene = buildScene(frameScene(s, desc, 1));
  EXPECT_NEAR(scene->view.camera.eye.x(), 2, 1e-9);
  EXPECT_NEAR(scene->view.camera.eye.z(), 0, 1e-9);
}

TEST(Animation, FrameAloneEqualsFrameInARun) {
  TempDir dir;
  json s = json::parse(R"({"field": {"type": "charges", "charges": [{"position": [0.2, 0, 0]}]},
    "image": {"width": 24, "height": 16},
    "animation": {"frames": 3, "orbit": {"degrees": 90}, "keys": {"model.gamma": [[0, 1], [2, 2]]}},
    "output": "run/f_##.exr"})");
  test::writeText(dir.file("s.json"), s.dump());
  test::fs::create_directories(dir.file("run"));
  test::fs::create_directories(dir.file("alone"));
  ASSERT_EQ(test::runFieldray("render " + dir.file("s.json") + " -q"), 0);
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(test::fs::exists(dir.file("run/f_0" + std::to_string(k) + ".exr")));
  ASSERT_EQ(test::runFieldray("render " + dir.file("s.json") + " -q --frames 1 -o " +
                              dir.file("alone/f_##.exr")),
            0);
  EXPECT_FALSE(test::fs::exists(dir.file("alone/f_00.exr")));
  ImageMetadata m;
  const PropertyImage a = readPropertyImage(dir.file("run/f_01.exr"), m),
                      b = readPropertyImage(dir.file("alone/f_01.exr"), m);
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.C, b.C);
  const PropertyImage c = readPropertyImage(dir.file("run/f_02.exr"), m);
  EXPECT_NE(a.A, c.A);
  std::string err;
  EXPECT_EQ(test::runFieldray("render " + dir.file("s.json") + " -q --frames 5", &err), 2);
  EXPECT_NE(err.find("--frames"), std::string::npos) << err;
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

TEST(Sweep, SheetSizeAndOrder) {
  TempDir dir;
  json s = json::parse(
      R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}], "range": [0, 20]},
    "mode": "xray", "image": {"width": 10, "height": 8}, "model": {"gamma": 1}})");
  test::writeText(dir.file("s.json"), s.dump());
  ASSERT_EQ(test::runFieldray("sweep " + dir.file("s.json") +
                              " --set-grid model.tau=1,8 --set-grid xray.invert=false,true -o " +
                              dir.file("sheet.exr")),
            0);
  auto in = OIIO::ImageInput::open(dir.file("sheet.exr"));
  ASSERT_TRUE(in);
  const auto& spec = in->spec();
  EXPECT_EQ(spec.width, 2 * (10 + 4) + 4);  // columns: xray.invert
  EXPECT_EQ(spec.height, 2 * (8 + 4) + 4);  // rows: model.tau
  std::vector<float> px(spec.image_pixels() * spec.nchannels);
  in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, px.data());
  auto red = [&](int row, int col, int x, int y) {
    return px[(std::size_t(4 + row * 12 + y) * spec.width + 4 + col * 14 + x) * spec.nchannels];
  };
  EXPECT_LT(red(0, 1, 5, 4), red(0, 0, 5, 4));  // invert: light on dark
  EXPECT_LT(red(1, 0, 5, 4), red(0, 0, 5, 4));  // τ = 8 transmits less than τ = 1
  EXPECT_GT(red(1, 1, 5, 4), red(0, 1, 5, 4));
}

TEST(Threshold, ExrCarriesTheSurfaceChannels) {
  TempDir dir;
  json s = json::parse(R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}]},
    "mode": "threshold", "threshold": {"value": 3}, "image": {"width": 8, "height": 8}})");
  test::writeText(dir.file("s.json"), s.dump());
  ASSERT_EQ(test::runFieldray("render " + dir.file("s.json") + " -o " + dir.file("t.exr")), 0);
  auto in = OIIO::ImageInput::open(dir.file("t.exr"));
  for (const char* c : {"R", "G", "B", "Z", "A", "N.x", "N.y", "N.z"})
    EXPECT_GE(in->spec().channelindex(c), 0) << c;
}

}  // namespace
}  // namespace fieldray
