// An animation's look holds still (session/animation_look.h): the colour ranges are resolved
// once over the frames, the framing camera frames one box; "ranges": "frame" opts out.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "fieldray/io/image/image_io.h"
#include "fieldray/scene/animation.h"
#include "fieldray/session/animation_look.h"
#include "fieldray/session/session.h"
#include "fieldray/trace/camera.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using test::TempDir;

std::pair<double, double> valueRange(const std::string& exr) {
  ImageMetadata metadata;
  readPropertyImage(exr, metadata);
  std::istringstream in(test::metadataValue(metadata, "fieldray:range:value"));
  double lo = 0, hi = 0;
  EXPECT_TRUE(in >> lo >> hi) << exr << " has no fieldray:range:value";
  return {lo, hi};
}

TEST(AnimationLook, TheColourRangesAreTheWholeAnimationsUnlessAskedPerFrame) {
  // ρ = 0.5 in [0, 3]³, seen orthographically down z by every pixel: Λ = 1.5 (γ = 1), and
  // I = (1 − e^(−τΛ))/τ (docs/design.md §1) is one value per frame; τ runs 1, 2, 3, 4.
  TempDir dir;
  test::writeRawFloat(dir.file("c.raw"), 4, 4, 4, [](int, int, int) { return 0.5; });
  json s{{"field",
          {{"type", "raw"},
           {"file", "c.raw"},
           {"dims", {4, 4, 4}},
           {"dtype", "float32"},
           {"range", {0, 1}}}},
         {"fit", "none"},
         {"camera",
          {{"projection", "orthographic"},
           {"eye", {1.5, 1.5, 10}},
           {"target", {1.5, 1.5, 1.5}},
           {"height", 2}}},
         {"image", {{"width", 16}, {"height", 16}}},
         {"model", {{"tau", 1}, {"gamma", 1}, {"step", 0.5}}},
         {"color", {{"value", {{"property", "I"}}}}},
         {"output", "f.exr"},
         {"animation", {{"frames", 4}, {"keys", {{"model.tau", {{0, 1}, {3, 4}}}}}}}};
  const auto I = [](double tau) { return (1 - std::exp(-1.5 * tau)) / tau; };
  test::writeText(dir.file("a.json"), s.dump());
  std::string err;
  ASSERT_EQ(test::runFieldray("render " + dir.file("a.json") + " -q", &err), 0) << err;
  for (int k = 0; k < 4; ++k) {
    const auto [lo, hi] = valueRange(dir.file("f_000" + std::to_string(k) + ".exr"));
    EXPECT_NEAR(lo, I(4), 1e-5) << k;
    EXPECT_NEAR(hi, I(1), 1e-5) << k;
  }
  // A part of the animation maps as the whole does.
  ASSERT_EQ(test::runFieldray("render " + dir.file("a.json") + " -q --frames 2", &err), 0) << err;
  EXPECT_NEAR(valueRange(dir.file("f_0002.exr")).second, I(1), 1e-5);
  s["animation"]["ranges"] = "frame";
  test::writeText(dir.file("b.json"), s.dump());
  ASSERT_EQ(test::runFieldray("render " + dir.file("b.json") + " -q", &err), 0) << err;
  for (int k = 0; k < 4; ++k) {
    const auto [lo, hi] = valueRange(dir.file("f_000" + std::to_string(k) + ".exr"));
    EXPECT_NEAR(lo, I(1 + k), 1e-5) << k;
    EXPECT_NEAR(hi, I(1 + k), 1e-5) << k;
  }
}

TEST(AnimationLook, AFramingCameraFramesOneBoxForEveryFrame) {
  // A Gaussian blob whose range shrinks from [0, 1] to [0, 0.02]: more of it is visible each
  // frame, so each frame alone would frame a larger box.
  TempDir dir;
  test::writeRawFloat(dir.file("g.raw"), 33, 33, 33, [](int i, int j, int k) {
    const double x = (i - 16) / 5.0, y = (j - 16) / 5.0, z = (k - 16) / 5.0;
    return std::exp(-(x * x + y * y + z * z));
  });
  const json s{
      {"field", {{"type", "raw"}, {"file", "g.raw"}, {"dims", {33, 33, 33}}, {"dtype", "float32"}}},
      {"image", {{"width", 48}, {"height", 32}}},
      {"animation",
       {{"frames", 5},
        {"orbit", {{"degrees", 90}}},
        {"keys", {{"field.range", {{0, {0, 1}}, {4, {0, 0.02}}}}}}}}};
  const auto session = Session::fromJson(s, dir.file("s.json"));
  const SceneDesc desc = session->parse(s);
  const AnimationLook look = resolveAnimationLook(*session, s, desc);
  ASSERT_TRUE(look.box);
  EXPECT_EQ(look.sampledFrames, 5);
  std::vector<double> alone, held;
  for (int k = 0; k < 5; ++k) {
    const Rendering own = session->render(frameScene(s, desc, k));
    const Rendering fixed = session->render(applyAnimationLook(look, frameScene(s, desc, k)));
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(look.box->first[a], own.view.framedLo[a]) << k;
      EXPECT_GE(look.box->second[a], own.view.framedHi[a]) << k;
    }
    // The frame's own scene, as its metadata holds it, frames the same box when rendered alone.
    json frameJson;
    for (const auto& [key, value] : fixed.image.metadata)
      if (key == "fieldray:scene") frameJson = json::parse(value);
    // Frame 0 is not orbited and keeps the framing camera with its box; an orbited frame holds
    // the orbited camera itself (a still scene has no orbit).
    ASSERT_TRUE(frameJson["camera"].contains(k == 0 ? "box" : "eye")) << k << frameJson.dump();
    const auto single = Session::fromJson(frameJson, dir.file("s.json"));
    const Rendering again = single->render(single->parse(frameJson));
    EXPECT_LT((again.view.camera.eye - fixed.view.camera.eye).length(), 1e-9) << k;
    EXPECT_LT((again.view.camera.target - fixed.view.camera.target).length(), 1e-9) << k;
    EXPECT_LT((again.view.camera.up - fixed.view.camera.up).length(), 1e-9) << k;
    alone.push_back((own.view.camera.eye - own.view.camera.target).length());
    held.push_back((fixed.view.camera.eye - fixed.view.camera.target).length());
  }
  EXPECT_GT(alone.back() - alone.front(), 0.05) << "the frames alone frame different boxes";
  for (int k = 1; k < 5; ++k) EXPECT_DOUBLE_EQ(held[k], held[0]) << k;
  // The held box is the last frame's, which shows the most, framed as a box: a frame alone
  // then fits its own silhouette (closer), which the held camera does not follow from frame
  // to frame.
  const CameraDesc boxed = framingCamera(look.box->first, look.box->second, CameraDesc{}, 48, 32);
  EXPECT_DOUBLE_EQ(held[0], (boxed.eye - boxed.target).length());
  EXPECT_LE(alone.back(), held[0]);
}

}  // namespace
}  // namespace fieldray
