// Scene parsing: defaults, overrides, and one error per class of bad value, each naming the
// file and the JSON path.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "fieldray/scene/scene_parse.h"
#include "fieldray/session/session.h"
#include "fieldray/util/error.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;

json minimal() {
  return json::parse(R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}]}})");
}

/// Expects parseScene to fail naming `path`; returns the message.
std::string expectError(const json& scene, const std::string& path) {
  try {
    parseScene(scene, "dir/s.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "dir/s.json");
    EXPECT_EQ(e.jsonPath(), path) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error for " << path;
  return "";
}

TEST(SceneParse, Defaults) {
  const SceneDesc d = parseScene(minimal(), "dir/s.json");
  EXPECT_EQ(d.fit, Fit::Unit);
  EXPECT_FALSE(d.camera.given);
  EXPECT_EQ(d.image.width, 512);
  EXPECT_EQ(d.model.tau, 1);
  EXPECT_EQ(d.model.phase, PhaseMode::None);
  EXPECT_EQ(d.color.hue.property, Property::M);
  EXPECT_EQ(d.color.saturation.property, Property::D);
  EXPECT_EQ(d.color.value.property, Property::I);
}

TEST(SceneParse, RelativePathsResolveAgainstTheSceneFolder) {
  json s =
      json::parse(R"({"field": {"type": "vdb", "file": "../data/a.vdb"}, "output": "out/x.png"})");
  const SceneDesc d = parseScene(s, "scenes/s.json");
  EXPECT_EQ(d.field.file, "data/a.vdb");
  EXPECT_EQ(d.output, "scenes/out/x.png");
}

TEST(SceneParse, LightsSwitchOnTheShadedPhaseFunction) {
  json s = minimal();
  s["lights"] = json::parse(R"([{"direction": [0, 0, 2], "weight": 0.5}])");
  const SceneDesc d = parseScene(s, "s.json");
  EXPECT_EQ(d.model.phase, PhaseMode::Shaded);
  EXPECT_DOUBLE_EQ(d.lights[0].direction.z(), 1);
}

TEST(SceneParse, OverridesUseDottedPathsAndJsonValues) {
  json s = minimal();
  applyOverride(s, "model.tau=3.5");
  applyOverride(s, "camera.eye=[1,2,3]");
  applyOverride(s, "output=out.png");
  applyOverride(s, "field.charges[0].charge=-2");
  EXPECT_EQ(s["model"]["tau"], 3.5);
  EXPECT_EQ(s["camera"]["eye"][2], 3);
  EXPECT_EQ(s["output"], "out.png");
  EXPECT_EQ(s["field"]["charges"][0]["charge"], -2);
  EXPECT_THROW(applyOverride(s, "noequals"), InputError);
  EXPECT_THROW(applyOverride(s, "field.charges[5].charge=1"), InputError);
  // A key path deeper than a file may nest is refused before it is walked (65,000 components
  // overflowed the stack); one at the cap's edge is fine.
  std::string deep = "model";
  for (int i = 0; i < 70000; ++i) deep += ".a";
  try {
    applyOverride(s, deep + "=1");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nests deeper than 256"), std::string::npos) << e.what();
    EXPECT_LT(std::string(e.what()).size(), 200u);
  }
  std::string fine = "x";
  for (int i = 0; i < 200; ++i) fine += ".a";
  EXPECT_NO_THROW(applyOverride(s, fine + "=1"));
}

TEST(SceneParse, AttributeNamesAreShortAndPlainAtParseTime) {
  // OpenEXR cuts channel names at 255 bytes, so a name of 300 made NAME.peak and NAME.mean one
  // channel; a NUL in a name cut the message short.
  json s = minimal();
  s["field"]["attributes"] = {{std::string(300, 't'), {{"grid", "temperature"}}}};
  const std::string longName = expectError(s, "field.attributes");
  EXPECT_NE(longName.find("at most 64 characters"), std::string::npos) << longName;
  EXPECT_LT(longName.size(), 300u);
  s["field"]["attributes"] = {{std::string("te\0mp", 6), {{"grid", "temperature"}}}};
  const std::string nul = expectError(s, "field.attributes");
  EXPECT_NE(nul.find("te?mp"), std::string::npos) << nul;
  EXPECT_NE(nul.find("letter or _"), std::string::npos) << nul;
}

TEST(SceneParse, ADescriptionEditedAfterParseIsCheckedAsTheParserChecksIt) {
  // The C++ API: a SceneDesc edited after parse() reached Embree's assertions (width 0, eye ==
  // target, zoom 0, up 0), a march that never ended (step 0 or NaN) or NaN pixels (τ NaN).
  auto session = Session::fromJson(minimal(), "api.json");
  const SceneDesc good =
      session->parse(session->withOverrides({}, {"image.width=8", "image.height=8"}));
  const std::vector<std::pair<std::string, std::function<void(SceneDesc&)>>> edits = {
      {"image.width", [](SceneDesc& d) { d.image.width = 0; }},
      {"image.width", [](SceneDesc& d) { d.image.width = -5; }},
      {"camera.zoom", [](SceneDesc& d) { d.camera.zoom = 0; }},
      {"camera.zoom", [](SceneDesc& d) { d.camera.zoom = NAN; }},
      {"camera.up", [](SceneDesc& d) { d.camera.up = Vec3d(0, 0, 0); }},
      {"camera", [](SceneDesc& d) { d.camera.given = true, d.camera.eye = d.camera.target; }},
      {"model.step", [](SceneDesc& d) { d.model.step = 0; }},
      {"model.step", [](SceneDesc& d) { d.model.step = NAN; }},
      {"model.tau", [](SceneDesc& d) { d.model.tau = NAN; }},
  };
  for (const auto& [path, edit] : edits) {
    SceneDesc d = good;
    edit(d);
    try {
      session->render(d);
      ADD_FAILURE() << path << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.jsonPath(), path) << e.what();
    }
  }
  EXPECT_NO_THROW(session->render(good));
  // Numbers in the message keep their digits: 1e-300 was "0.000000".
  {
    SceneDesc d = good;
    d.model.step = 1e-300;
    try {
      session->render(d);
      ADD_FAILURE() << "step 1e-300: no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("got 1e-300"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("[0.0001, 10000]"), std::string::npos) << e.what();
    }
  }
  // A patch that is not an object is refused as input, not a nlohmann::type_error.
  EXPECT_THROW(session->withOverrides(json::array({1, 2})), InputError);
  // writeRendered checks the image it is given (a wrong width read past the buffer).
  RenderedImage image = session->render(good).image;
  image.width = 9;
  test::TempDir dir;
  EXPECT_THROW(writeRendered(image, {dir.file("x.png")}), InputError);
  image.width = 8;
  image.channels.front().second.pop_back();
  EXPECT_THROW(writeRendered(image, {dir.file("x.exr")}), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.exr")));
}

TEST(SceneParse, ACameraBlockWithoutEyeOrViewIsAFramingCamera) {
  // `--set camera.zoom=2` on a scene without a camera block made {"camera": {"zoom": 2}}, and
  // parsing said "missing required key eye" where `--zoom 2` worked.
  json s = minimal();
  applyOverride(s, "camera.zoom=2");
  const SceneDesc d = parseScene(s, "s.json");
  EXPECT_FALSE(d.camera.given);
  EXPECT_EQ(d.camera.view, CameraView::Auto);
  EXPECT_EQ(d.camera.zoom, 2);
  s["camera"] = {{"target", {0, 0, 0}}};  // a target without an eye is still an error
  expectError(s, "camera");
}

TEST(SceneParse, ErrorsNameTheJsonPath) {
  json s = minimal();
  s["model"] = {{"tau", -1}};
  expectError(s, "model.tau");
  s = minimal();
  s["model"] = {{"tua", 1}};
  expectError(s, "model.tua");
  s = minimal();
  s["image"] = {{"width", 0}};
  expectError(s, "image.width");
  s = minimal();
  s["image"] = {{"width", 16384}, {"height", 16384}};
  expectError(s, "image");
  s = minimal();
  s["camera"] = {{"eye", {0, 0, 0}}, {"target", {0, 0, 0}}};
  expectError(s, "camera");
  s = minimal();
  s["camera"] = {{"eye", {0, 0, 1}}, {"up", {0, 0, 1}}};
  expectError(s, "camera");
  s = minimal();
  s["camera"] = {{"eye", {0, "a", 1}}};
  expectError(s, "camera.eye[1]");
  s = minimal();
  s["field"]["type"] = "cube";
  expectError(s, "field.type");
  s = minimal();
  s["field"]["range"] = {2, 1};
  expectError(s, "field.range");
  s = minimal();
  s["field"]["charges"][0]["position"] = {0, 0};
  expectError(s, "field.charges[0].position");
  expectError(
      json::parse(
          R"({"field": {"type": "raw", "file": "a.raw", "dims": [4, 4, 1], "dtype": "float32"}})"),
      "field.dims[2]");
  expectError(
      json::parse(
          R"({"field": {"type": "raw", "file": "a.raw", "dims": [4, 4, 4], "dtype": "half"}})"),
      "field.dtype");
  s = minimal();
  s["color"] = {{"hue", "Q"}};
  expectError(s, "color.hue");
  s = minimal();
  s["color"] = {{"value", {{"property", "I"}, {"percentile", {5, 200}}}}};
  expectError(s, "color.value.percentile");
  s = minimal();
  s["lights"] = {{{"direction", {0, 0, 0}}}};
  expectError(s, "lights[0].direction");
  s = minimal();
  s["clip"] = {{{"point", {0, 0, 0}}, {"normal", {0, 0, 0}}}};
  expectError(s, "clip[0].normal");
  s = minimal();
  s["model"] = {{"phase", "paper"}};
  expectError(s, "model.phase");
  s = minimal();
  s["mode"] = "threshold";
  expectError(s, "threshold");
  s["threshold"] = {{"value", 1}, {"window", {0, 1}}};
  expectError(s, "threshold.window");
  s = minimal();
  s["mode"] = "slice";
  s["slices"] = {{{"axis", "w"}}};
  expectError(s, "slices[0].axis");
  s = minimal();
  s["animation"] = {{"frames", 4}, {"keys", {{"model.tau", {{0, 1}, {0, 2}}}}}};
  expectError(s, "animation.keys.model.tau[1][0]");
  expectError(json::parse(R"({"camera": {"eye": [0, 0, 1]}})"), "");
  expectError(json::parse("[1, 2]"), "");
}

TEST(SceneParse, ColorChannelsTakePropertiesConstantsAndRanges) {
  json s = minimal();
  s["color"] = json::parse(R"({"hue": {"property": "C", "range": [0.5, 2], "invert": true},
                               "saturation": 0.8, "value": {"property": "I", "percentile": [1, 99]},
                               "hue_degrees": [200, 20], "background": [1, 1, 1]})");
  const ColorDesc c = parseScene(s, "s.json").color;
  EXPECT_EQ(c.hue.property, Property::C);
  EXPECT_EQ(c.hue.rangeMode, ChannelDesc::RangeMode::Fixed);
  EXPECT_TRUE(c.hue.invert);
  EXPECT_EQ(c.saturation.source, ChannelDesc::Source::Constant);
  EXPECT_EQ(c.value.rangeMode, ChannelDesc::RangeMode::Percentile);
  EXPECT_EQ(c.hueLow, 200);
  EXPECT_EQ(c.background.x(), 1);
}

}  // namespace
}  // namespace fieldray
