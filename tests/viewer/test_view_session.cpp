// The viewer's session without HTTP: patches of view keys only, frames that are the
// render of the patched scene bit for bit, saved scenes that reproduce the frame from another
// folder, a render that stops when superseded, and property images re-mapped only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"
#include "fieldray/util/temp_files.h"
#include "fieldray/viewer/view_session.h"
#include "test_util.h"
#include "viewer/request_policy.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using test::TempDir;

/// v = i + 2j + 3k on an 8×6×5 lattice, fitted into the unit box.
json gridScene(TempDir& dir) {
  test::writeRawFloat(dir.file("v.raw"), 8, 6, 5,
                      [](int i, int j, int k) { return i + 2.0 * j + 3.0 * k; });
  return json{
      {"field", {{"type", "raw"}, {"file", "v.raw"}, {"dims", {8, 6, 5}}, {"dtype", "float32"}}},
      {"camera", {{"view", "iso"}}},
      {"image", {{"width", 24}, {"height", 20}}},
      {"model", {{"tau", 2.0}, {"gamma", 1.0}}},
      {"output", "out.png"}};
}

/// The channels of a frame as the page reads them back from the wire.
std::map<std::string, std::vector<float>> decode(const std::string& bytes, json& header) {
  EXPECT_EQ(bytes.substr(0, 4), "FRF1");
  std::uint32_t n = 0;
  for (int b = 3; b >= 0; --b) n = n << 8 | static_cast<unsigned char>(bytes[4 + b]);
  EXPECT_EQ(n % 4, 0u);
  header = json::parse(bytes.substr(8, n));
  const std::size_t pixels =
      header["width"].get<std::size_t>() * header["height"].get<std::size_t>();
  std::size_t offset = 8 + n;
  const unsigned char* mask = reinterpret_cast<const unsigned char*>(bytes.data() + offset);
  offset += (pixels + 7) / 8 + (4 - (pixels + 7) / 8 % 4) % 4;
  std::map<std::string, std::vector<float>> channels;
  for (const auto& name : header["channels"]) {
    std::vector<float> values(pixels, 0.0f);
    const bool sparse = std::count(header["sparse"].begin(), header["sparse"].end(), name) > 0;
    for (std::size_t i = 0; i < pixels; ++i) {
      if (sparse && !(mask[i / 8] >> (i % 8) & 1)) continue;
      std::memcpy(&values[i], bytes.data() + offset, sizeof(float));
      offset += sizeof(float);
    }
    channels[name.get<std::string>()] = std::move(values);
  }
  EXPECT_EQ(offset, bytes.size());
  return channels;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ViewSession, PatchesChangeViewKeysOnly) {
  TempDir dir;
  const auto session = ViewSession::openScene(gridScene(dir), dir.file("scene.json"));
  for (const char* bad : {R"({"field": {"file": "/etc/passwd"}})", R"({"field": {"type": "vdb"}})",
                          R"({"bounds": []})", R"({"fit": "none"})", R"({"output": "/tmp/x.png"})",
                          R"({"animation": {"frames": 2}})", R"([1, 2])"}) {
    const std::string message = errorOf([&] { session->patchedScene(json::parse(bad)); });
    EXPECT_NE(message.find("scene.json"), std::string::npos) << bad << ": " << message;
  }
  EXPECT_NE(errorOf([&] {
              session->patchedScene(json::parse(R"({"field": {"grid": "x"}})"));
            }).find("field.grid: a data-bearing key"),
            std::string::npos);
  // The parser still judges the values of view keys.
  EXPECT_NE(errorOf([&] {
              session->patchedScene(json::parse(R"({"model": {"tau": -1}})"));
            }).find("model.tau"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              session->patchedScene(json::parse(R"({"image": {"width": 5000, "height": 5000}})"));
            }).find("at most 4096"),
            std::string::npos);
  const json patched = session->patchedScene(
      json::parse(R"({"field": {"range": [0, 10]}, "model": {"tau": 3}, "mode": "xray"})"));
  EXPECT_EQ(patched["field"]["range"], json::parse("[0, 10]"));
  EXPECT_EQ(patched["model"]["tau"], 3);
  EXPECT_EQ(patched["model"]["gamma"], 1.0);  // a merge patch keeps what it does not name
}

TEST(ViewSession, TheInfoCarriesTheDataHistogramForTheRangeEditor) {
  // v = 10 x on [0, 1] (fit none): the lattice's points at x = (i + ½)/48 fill each of the 64
  // bins of [0, 10] equally but for the rounding of 48 points into 64 bins: 3 bins in 4 get one
  // column of 48² samples, none two (the bins are 1.33 columns wide).
  TempDir dir;
  test::writeRawFloat(dir.file("x.raw"), 2, 2, 2, [](int i, int, int) { return 10.0 * i; });
  const json s{{"field",
                {{"type", "raw"},
                 {"file", "x.raw"},
                 {"dims", {2, 2, 2}},
                 {"dtype", "float32"},
                 {"transfer", {{0, 0}, {5, 1}, {10, 0}}}}},
               {"fit", "none"},
               {"image", {{"width", 8}, {"height", 8}}}};
  const json info = ViewSession::openScene(s, dir.file("scene.json"))->info();
  const json& h = info["histogram"];
  EXPECT_EQ(h["lo"], 0);
  EXPECT_EQ(h["hi"], 10);
  ASSERT_EQ(h["counts"].size(), 64u);
  double total = 0;
  for (const json& c : h["counts"]) {
    total += c.get<double>();
    EXPECT_TRUE(c == 0 || c == 48 * 48) << c;
  }
  EXPECT_EQ(total, 48.0 * 48 * 48);
  EXPECT_EQ(info["transfer"], json({{0, 0}, {5, 1}, {10, 0}}));
}

TEST(ViewSession, AFrameIsTheRenderOfThePatchedScene) {
  TempDir dir;
  const json scene = gridScene(dir);
  const auto session = ViewSession::openScene(scene, dir.file("scene.json"));
  const json patch = json::parse(
      R"({"camera": {"view": null, "eye": [1.2, 0.7, 1.5], "target": [0, 0, 0]},
          "model": {"tau": 4, "gamma": 2}, "field": {"range": [0, 20]}})");
  json header;
  auto channels = decode(session->render(patch).encode(), header);
  EXPECT_EQ(header["width"], 24);
  EXPECT_EQ(header["mode"], "emitter");
  EXPECT_EQ(header["camera"]["eye"], json::parse("[1.2, 0.7, 1.5]"));

  json patched = scene;
  patched.merge_patch(patch);
  const SceneDesc desc = parseScene(patched, dir.file("scene.json"));
  const RenderedImage truth =
      renderImage(*loadSceneData(desc), makeView(*loadSceneData(desc), desc));
  ASSERT_EQ(truth.channels.size(), channels.size());
  std::size_t covered = 0;
  for (const auto& [name, values] : truth.channels) {
    ASSERT_EQ(channels.count(name), 1u) << name;
    EXPECT_EQ(channels[name], values) << name;  // bit-identical
  }
  for (float a : channels["A"]) covered += a > 0;
  EXPECT_GT(covered, 100u);
  // Sparse on the wire: fewer bytes than the dense channels when pixels see nothing.
  EXPECT_LT(header["covered"].get<std::size_t>(), 24u * 20u);
  EXPECT_GE(header["covered"].get<std::size_t>(), covered);
}

TEST(ViewSession, ShadedModesCarryTheirRgb) {
  TempDir dir;
  const auto session = ViewSession::openScene(gridScene(dir), dir.file("scene.json"));
  json header;
  auto channels = decode(
      session->render(json::parse(R"({"mode": "threshold", "threshold": {"value": 12}})")).encode(),
      header);
  ASSERT_EQ(channels.count("R"), 1u);
  float brightest = 0;
  for (float r : channels["R"]) brightest = std::max(brightest, r);
  EXPECT_GT(brightest, 0.2f);
}

TEST(ViewSession, ASavedSceneReproducesTheViewFromAnotherFolder) {
  TempDir dir, elsewhere;
  const auto session = ViewSession::openScene(gridScene(dir), dir.file("scene.json"));
  const json patch = json::parse(R"({"model": {"tau": 5}, "color": {"map": "viridis"}})");
  const json saved = session->exportScene(patch);
  EXPECT_FALSE(saved.contains("output"));
  EXPECT_TRUE(std::filesystem::path(saved["field"]["file"].get<std::string>()).is_absolute());
  const std::string file = elsewhere.file("saved.json");
  const SceneDesc desc = parseScene(saved, file);
  const auto data = loadSceneData(desc);
  const RenderedImage again = renderImage(*data, makeView(*data, desc));
  json header;
  auto channels = decode(session->render(patch).encode(), header);
  for (const auto& [name, values] : again.channels) EXPECT_EQ(channels[name], values) << name;
  // The exported PNG is what `fieldray render` writes (a PNG file's signature, non-empty).
  const std::string png = session->exportImage(patch, "png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_NE(errorOf([&] { session->exportImage(patch, "bmp"); }), "");
}

TEST(ViewSession, ASupersededRenderStops) {
  TempDir dir;
  const auto session = ViewSession::openScene(gridScene(dir), dir.file("scene.json"));
  EXPECT_THROW(session->render(json::object(), [] { return true; }), RenderCancelled);
  EXPECT_NO_THROW(session->render(json::object(), [] { return false; }));
}

TEST(ViewSession, ExportsStopWhenCancelledAndAnalyticScenesExport) {
  const auto session = ViewSession::openScene(
      json::parse(R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0],
                      "charge": 1}], "box": [[-1, -1, -1], [1, 1, 1]], "range": [0, 4]},
                      "image": {"width": 16, "height": 16}})"),
      "charges.json");
  EXPECT_FALSE(session->exportScene(json::object())["field"].contains("file"));
  EXPECT_EQ(session->exportImage(json::object(), "png").substr(1, 3), "PNG");
  EXPECT_THROW(session->exportImage(json::object(), "png", [] { return true; }), RenderCancelled);
}

TEST(ViewSession, ARequestsWorkIsBounded) {
  TempDir dir;
  const auto session = ViewSession::openScene(gridScene(dir), dir.file("scene.json"));
  // 4096² pixels at a step of 1e-4 voxels: ~1e15 samples, days of CPU.
  const json huge = json::parse(R"({"image": {"width": 4096, "height": 4096},
                                    "model": {"step": 1e-4}})");
  EXPECT_NE(errorOf([&] { session->render(huge); }).find("model.step"), std::string::npos);
  EXPECT_NE(errorOf([&] { session->exportImage(huge, "png"); }).find("model.step"),
            std::string::npos);
  json lights = json::array();
  for (int i = 0; i < 65; ++i) lights.push_back({{"direction", {0, 0, 1}}});
  EXPECT_NE(errorOf([&] {
              session->render({{"lights", lights}});
            }).find("lights"),
            std::string::npos);
  lights.erase(lights.begin());  // 64: within the bound
  EXPECT_EQ(errorOf([&] { session->render({{"lights", lights}}); }), "");
}

TEST(RequestPolicy, HostOriginAndTokenDecideWhatIsServed) {
  const std::string token = "0123456789abcdef0123456789abcdef";
  auto status = [](const viewer::RequestPolicy& p, const char* host, const char* origin,
                   const char* token) {
    const auto refusal = p.screen("GET", "/api/info", host, origin, token, nullptr, -1);
    return refusal ? refusal->status : 200;
  };
  const viewer::RequestPolicy loopback("127.0.0.1", 8765, token);
  EXPECT_EQ(status(loopback, "127.0.0.1:8765", nullptr, token.c_str()), 200);
  EXPECT_EQ(status(loopback, "LOCALHOST:8765", "http://localhost:8765", token.c_str()), 200);
  EXPECT_EQ(status(loopback, "attacker.example", nullptr, token.c_str()), 403);
  EXPECT_EQ(status(loopback, "192.168.1.5:8765", nullptr, token.c_str()), 403);
  EXPECT_EQ(status(loopback, "127.0.0.1:8765", "http://evil.example", token.c_str()), 403);
  EXPECT_EQ(status(loopback, "127.0.0.1:8765", nullptr, "0"), 403);
  EXPECT_EQ(status(loopback, "127.0.0.1:8765", nullptr, nullptr), 403);
  // A wildcard bind answers to the machine's other names, still only with the token, and an
  // Origin must be the Host it is sent to.
  const viewer::RequestPolicy wildcard("0.0.0.0", 8765, token);
  EXPECT_EQ(status(wildcard, "192.168.1.5:8765", nullptr, token.c_str()), 200);
  EXPECT_EQ(status(wildcard, "192.168.1.5:8765", "http://192.168.1.5:8765", token.c_str()), 200);
  EXPECT_EQ(status(wildcard, "192.168.1.5:8765", "http://evil.example:8765", token.c_str()), 403);
  EXPECT_EQ(status(wildcard, "192.168.1.5:9999", nullptr, token.c_str()), 403);
  EXPECT_EQ(status(wildcard, "192.168.1.5:8765", nullptr, nullptr), 403);
}

TEST(PrivateFolder, IsOnlyItsOwnersAndGoesAwayWithItsContents) {
  std::string path;
  {
    const PrivateFolder folder;
    path = folder.path();
    const auto perms = std::filesystem::status(path).permissions();
    EXPECT_EQ(perms & std::filesystem::perms::all, std::filesystem::perms::owner_all);
    std::ofstream(path + "/x.png") << "x";
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(ViewSession, APropertyImageChangesColourOnly) {
  TempDir dir;
  json scene = gridScene(dir);
  const auto session = ViewSession::openScene(scene, dir.file("scene.json"));
  const std::string exr = dir.file("props.exr");
  {
    std::ofstream out(exr, std::ios::binary);
    out << session->exportImage(json::object(), "exr");
  }
  const auto properties = ViewSession::openProperties(exr);
  EXPECT_TRUE(properties->propertiesOnly());
  EXPECT_EQ(properties->info()["kind"], "properties");
  EXPECT_NE(errorOf([&] {
              properties->patchedScene(json::parse(R"({"model": {"tau": 2}})"));
            }).find("changes only its \"color\""),
            std::string::npos);
  json a, b;
  auto saved =
      decode(properties->render(json::parse(R"({"color": {"map": "magma"}})")).encode(), a);
  auto traced = decode(session->render(json::object()).encode(), b);
  for (const char* c : {"M", "D", "I", "C", "A"}) EXPECT_EQ(saved[c], traced[c]) << c;
}

TEST(ViewSession, APropertyImageWithAttributesSendsTheirChannels) {
  // `fieldray view PROPS.exr` whose colour reads T.peak showed a black canvas: its frames held
  // M … A only, so the page coloured from zeros.
  TempDir dir;
  json scene = gridScene(dir);
  scene["field"]["attributes"] = {{"T", {{"type", "raw"}, {"file", "v.raw"}, {"dims", {8, 6, 5}},
                                         {"dtype", "float32"}}}};
  scene["color"] = {{"hue", "T.peak"}, {"saturation", 1}, {"value", "I"}};
  const auto session = ViewSession::openScene(scene, dir.file("scene.json"));
  const std::string exr = dir.file("props.exr");
  {
    std::ofstream out(exr, std::ios::binary);
    out << session->exportImage(json::object(), "exr");
  }
  const auto properties = ViewSession::openProperties(exr);
  json header;
  auto frame = decode(properties->render(json::object()).encode(), header);
  ASSERT_TRUE(frame.count("T.peak")) << header.dump();
  ASSERT_TRUE(frame.count("T.mean")) << header.dump();
  json tracedHeader;
  auto traced = decode(session->render(json::object()).encode(), tracedHeader);
  EXPECT_EQ(frame["T.peak"], traced["T.peak"]);
  EXPECT_GT(*std::max_element(frame["T.peak"].begin(), frame["T.peak"].end()), 10);
}

}  // namespace
}  // namespace fieldray
