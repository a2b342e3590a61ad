// Loaded data vs view: one load serves many views, a view key never reloads, a
// data-bearing key always does, and a view rendered from shared data equals a fresh build.
#include <gtest/gtest.h>

#include <cmath>

#include "fieldray/field/field.h"
#include "fieldray/scene/animation.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/session/session.h"
#include "fieldray/trace/render.h"
#include "fieldray/trace/tile_integrator.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using test::TempDir;

/// v = i + 2j + 3k on a 6×5×4 lattice, unit spacing, no fit: ρ is linear along every ray.
json linearScene(TempDir& dir) {
  test::writeRawFloat(dir.file("v.raw"), 6, 5, 4,
                      [](int i, int j, int k) { return i + 2.0 * j + 3.0 * k; });
  return json{
      {"field", {{"type", "raw"}, {"file", "v.raw"}, {"dims", {6, 5, 4}}, {"dtype", "float32"}}},
      {"fit", "none"},
      {"camera",
       {{"projection", "orthographic"},
        {"eye", {2.5, 2, 10}},
        {"target", {2.5, 2, 0}},
        {"height", 5.0}}},
      {"image", {{"width", 10}, {"height", 10}}},
      {"model", {{"tau", 1.0}, {"gamma", 1.0}, {"step", 0.5}}}};
}

SceneDesc parse(const json& s, const TempDir& dir) { return parseScene(s, dir.file("scene.json")); }

void expectSameImage(const PropertyImage& a, const PropertyImage& b) {
  ASSERT_EQ(a.pixelCount(), b.pixelCount());
  for (std::size_t i = 0; i < a.pixelCount(); ++i) {
    ASSERT_EQ(a.M[i], b.M[i]) << i;
    ASSERT_EQ(a.A[i], b.A[i]) << i;
    ASSERT_EQ(a.I[i], b.I[i]) << i;
    ASSERT_EQ(a.C[i], b.C[i]) << i;
  }
}

/// The session's one cache of loaded data, as these tests of the load-once rule use it.
struct SessionCache {
  std::unique_ptr<Session> session = Session::fromJson(json::object(), "cache");
  std::shared_ptr<const SceneData> get(const SceneDesc& desc, bool* loaded = nullptr) {
    return session->data(desc, nullptr, loaded);
  }
};

TEST(SceneData, ViewKeysReuseTheLoadDataKeysReload) {
  TempDir dir;
  const json base = linearScene(dir);
  SessionCache cache;
  bool loaded = false;
  const auto first = cache.get(parse(base, dir), &loaded);
  EXPECT_TRUE(loaded);

  // View keys, field.range included: the same load.
  for (const auto& [key, value] : std::vector<std::pair<std::string, json>>{
           {"model.tau", 3.0},
           {"field.range", json{0, 10}},
           {"camera.eye", json{1, 1, 9}},
           {"clip", json{{{"point", {2, 2, 2}}, {"normal", {1, 0, 0}}}}},
           {"mode", "xray"}}) {
    json s = base;
    applyOverride(s, key + "=" + value.dump());
    EXPECT_EQ(cache.get(parse(s, dir), &loaded), first) << key;
    EXPECT_FALSE(loaded) << key;
  }
  // Data-bearing keys: a new load each.
  for (const auto& [key, value] : std::vector<std::pair<std::string, json>>{
           {"field.spacing", json{1, 1, 2}}, {"fit", "unit"}}) {
    json s = base;
    applyOverride(s, key + "=" + value.dump());
    const auto other = cache.get(parse(s, dir), &loaded);
    EXPECT_TRUE(loaded) << key;
    EXPECT_NE(other, first) << key;
    EXPECT_EQ(cache.get(parse(base, dir), &loaded), cache.get(parse(base, dir))) << key;
  }
}

TEST(SceneData, ViewsOfOneLoadEqualFreshBuilds) {
  TempDir dir;
  const json base = linearScene(dir);
  const auto data = loadSceneData(parse(base, dir));
  json clipped = base, ranged = base;
  clipped["clip"] = {{{"point", {2.5, 2, 2}}, {"normal", {1, 0, 0}}}};
  ranged["field"]["range"] = {5, 15};
  for (const json& s : {base, clipped, ranged, base}) {
    const SceneDesc desc = parse(s, dir);
    const Scene shared{data, makeView(*data, desc)};
    expectSameImage(renderProperties(shared), renderProperties(*buildScene(desc)));
  }
  // The view's range is the normalisation: ρ(v) = (v − 5)/10 at the peak v = 5 + 2·4 + 3·3.
  const Scene view{data, makeView(*data, parse(ranged, dir))};
  EXPECT_DOUBLE_EQ(view.view.normalization.lo, 5);
  EXPECT_DOUBLE_EQ(view.view.normalization.hi(), 15);
  const Scene whole{data, makeView(*data, parse(base, dir))};
  EXPECT_DOUBLE_EQ(whole.view.normalization.hi(), 5 + 2 * 4 + 3 * 3);  // the data's max
  // The clip plane cuts S at x = 2.5: a pixel left of it keeps its ray, one right loses it.
  const Scene cut{data, makeView(*data, parse(clipped, dir))};
  const PropertyImage img = renderProperties(cut);
  EXPECT_GT(img.A[5 * 10 + 2], 0);
  EXPECT_EQ(img.A[5 * 10 + 7], 0);
}

TEST(SceneData, ModesWriteTheirNamedChannelsIntoOneFilm) {
  TempDir dir;
  json s = linearScene(dir);
  const auto data = loadSceneData(parse(s, dir));
  auto channels = [&](const json& scene, std::initializer_list<const char*> names) {
    const View view = makeView(*data, parse(scene, dir));
    const Film film = renderFilm(*data, view, *makeTileIntegrator(view));
    for (const char* n : names) EXPECT_TRUE(film.has(n)) << n;
    return film;
  };
  channels(s, {"M", "D", "I", "C", "A"});
  s["mode"] = "threshold";
  s["threshold"] = {{"value", 12}};
  const Film threshold = channels(s, {"Z", "A", "N.x", "N.y", "N.z"});
  EXPECT_EQ(threshold.rgb.size(), 3 * threshold.pixelCount());
  // Pixel (5, 5) looks down x = 2.75, y = 1.75 (y runs down): v = 12 at 3z = 12 − 2.75 − 3.5.
  EXPECT_NEAR(threshold["Z"][5 * 10 + 5], 10 - (12 - 2.75 - 3.5) / 3, 1e-6);
  s["mode"] = "slice";
  s["slices"] = {{"planes", {{{"axis", "z"}, {"at", 0.5}}}}, {"emitter", true}};
  const Film both = channels(s, {"M", "A", "slice.V", "slice.Z", "slice.A"});
  EXPECT_NEAR(both["slice.V"][5 * 10 + 5], 2.75 + 3.5 + 3 * 1.5, 1e-6);
  EXPECT_THROW(both["nope"], std::logic_error);

  // The developed slice image writes V, Z, A in that order.
  const View view = makeView(*data, parse(s, dir));
  const RenderedImage image = renderImage(*data, view);
  ASSERT_EQ(image.channels.size(), 3u);
  EXPECT_EQ(image.channels[0].first, "V");
  EXPECT_EQ(image.channels[2].first, "A");
}

// The field interface is checked at compile time; these are its verdicts on what it is given.
struct NotAField {};
struct ClaimsExactCells : GridField {
  static constexpr SegmentPath kSegmentPath = SegmentPath::ExactCells;  // but no integrateExact
};
static_assert(kIsField<GridField> && kIsField<ChargesField> && kIsField<TetMeshField>);
static_assert(!kIsField<NotAField>);
static_assert(kHasExactPath<TetMeshField>);
static_assert(kIsField<ClaimsExactCells> && !kHasExactPath<ClaimsExactCells>);

TEST(SceneData, AnimationLoadsOncePerDataChange) {
  TempDir dir;
  json s = linearScene(dir);
  s["output"] = "frame.exr";
  s["animation"] = {
      {"frames", 4},
      {"keys", {{"model.tau", {{0, 1}, {3, 2}}}, {"field.range", {{0, {0, 20}}, {3, {0, 10}}}}}}};
  test::writeText(dir.file("a.json"), s.dump());
  std::string err;
  ASSERT_EQ(test::runFieldray("render " + dir.file("a.json") + " --stats -q", &err), 0) << err;
  auto count = [&](const std::string& word) {
    int n = 0;
    for (std::size_t p = err.find(word); p != std::string::npos; p = err.find(word, p + 1)) ++n;
    return n;
  };
  // The small renders that fix the look over the animation load it; every frame reuses it.
  EXPECT_EQ(count("4 frames rendered small, 1 loads"), 1) << err;
  EXPECT_EQ(count("fieldray: load "), 0) << err;
  EXPECT_EQ(count("data reused"), 4) << err;
  // A keyframed data-bearing key (the spacing) reloads every frame (frame 0's load, the look's
  // last, is kept for frame 0).
  s["animation"]["keys"] = {{"field.spacing", {{0, {1, 1, 1}}, {3, {1, 1, 2}}}}};
  test::writeText(dir.file("b.json"), s.dump());
  ASSERT_EQ(test::runFieldray("render " + dir.file("b.json") + " --stats -q", &err), 0) << err;
  EXPECT_EQ(count("4 frames rendered small, 4 loads"), 1) << err;
  EXPECT_EQ(count("fieldray: load "), 3) << err;
  EXPECT_EQ(count("data reused"), 1) << err;
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

TEST(SceneData, FileSequencesLoadFrameKsFile) {
  EXPECT_EQ(sequenceFile("/a#b/smoke.####.vdb", 7), "/a#b/smoke.0007.vdb");
  EXPECT_EQ(sequenceFile("f_%03d.raw", 12), "f_012.raw");
  EXPECT_EQ(sequenceFile("f_%d.raw", 12345), "f_12345.raw");
  EXPECT_EQ(sequenceFile("plain.vdb", 3), "plain.vdb");
  EXPECT_EQ(sequenceFile("p%x.vdb", 3), "p%x.vdb");

  TempDir dir;
  json s = linearScene(dir);
  for (int k = 0; k < 3; ++k)  // frame k: v = (k + 1)(i + 2j + 3k)
    test::writeRawFloat(dir.file("seq." + std::to_string(k) + ".raw"), 6, 5, 4,
                        [&](int i, int j, int l) { return (k + 1) * (i + 2.0 * j + 3.0 * l); });
  s["field"]["file"] = "seq.%d.raw";
  s["field"]["range"] = {0, 60};
  s["animation"] = {{"frames", 3}};
  const SceneDesc desc = parse(s, dir);
  SessionCache cache;
  for (int k = 0; k < 3; ++k) {
    const SceneDesc frame = frameScene(s, desc, k);
    bool loaded = false;
    const auto data = cache.get(frame, &loaded);
    EXPECT_TRUE(loaded) << k;
    EXPECT_DOUBLE_EQ(data->valueRange().hi, (k + 1) * (5 + 8 + 9.0)) << k;
    // The frame equals a plain scene naming frame k's file.
    json plain = s;
    plain.erase("animation");
    plain["field"]["file"] = "seq." + std::to_string(k) + ".raw";
    expectSameImage(renderProperties(Scene{data, makeView(*data, frame)}),
                    renderProperties(*buildScene(parse(plain, dir))));
  }
}

}  // namespace
}  // namespace fieldray
