// The command line end to end: render to EXR and read the values back, `color` re-mapping,
// and one test per class of bad input (exit 2, one line naming file and JSON path, no output).
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <cmath>

#include "fieldray/color/color_map.h"
#include "fieldray/io/image/image_io.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::runFieldray;
using test::TempDir;
using json = nlohmann::json;

/// A constant field of 0.6 on a 4×4×4 grid of spacing 1, seen orthographically along −z.
json constantScene() {
  return json::parse(R"({
    "field": {"type": "raw", "file": "c.raw", "dims": [4, 4, 4], "dtype": "float32", "range": [0, 1]},
    "fit": "none",
    "camera": {"projection": "orthographic", "eye": [1.5, 1.5, 10], "target": [1.5, 1.5, 0], "height": 4},
    "image": {"width": 8, "height": 8},
    "model": {"tau": 2, "gamma": 1},
    "output": "out.png"
  })");
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::writeRawFloat(dir.file("c.raw"), 4, 4, 4, [](int, int, int) { return 0.6; });
    write(constantScene());
  }
  void write(const json& scene) { test::writeText(dir.file("s.json"), scene.dump()); }
  /// Runs `render` and expects exit 2 and one error line mentioning every string in `mentions`.
  void expectRejected(const std::string& args, const std::vector<std::string>& mentions) {
    test::expectRejected(args, mentions);
  }
  TempDir dir;
};

TEST_F(CliTest, RenderWritesPropertiesThatReadBack) {
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.exr") + " -o " +
                        dir.file("p.png")),
            0);
  ImageMetadata meta;
  const PropertyImage img = readPropertyImage(dir.file("p.exr"), meta);
  ASSERT_EQ(img.width, 8);
  // Pixel centres at x = 1.5 ± (k+0.5)·0.5: the box [0,3]² covers the middle 6×6 pixels.
  const double A = 1 - std::exp(-2 * 0.6 * 3);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const std::size_t i = std::size_t(y) * 8 + x;
      const bool inside = x >= 1 && x <= 6 && y >= 1 && y <= 6;
      EXPECT_NEAR(img.A[i], inside ? A : 0, 1e-6);
      EXPECT_NEAR(img.I[i], inside ? A / 2 : 0, 1e-6);
      EXPECT_NEAR(img.C[i], inside ? 8.5 : 0, 1e-5);
    }
  bool haveScene = false;
  for (const auto& [k, v] : meta) haveScene |= k == "fieldray:scene";
  EXPECT_TRUE(haveScene);
  EXPECT_TRUE(test::fs::exists(dir.file("p.png")));
}

TEST_F(CliTest, OutputFromSceneAndSetOverrides) {
  ASSERT_EQ(
      runFieldray("render " + dir.file("s.json") + " -q --set model.tau=4 --set output=o2.exr"), 0);
  ImageMetadata meta;
  const PropertyImage img = readPropertyImage(dir.file("o2.exr"), meta);
  EXPECT_NEAR(img.A[3 * 8 + 3], 1 - std::exp(-4 * 0.6 * 3), 1e-6);
}

/// Every channel of an image, through OpenImageIO (an outside reader, not the renderer's).
std::vector<float> rgb(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  std::vector<float> px(in->spec().image_pixels() * in->spec().nchannels);
  in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, px.data());
  return px;
}

TEST_F(CliTest, ColorRemapsWithoutTracingAndMatchesRender) {
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.exr")), 0);
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") +
                        " -q --set color.map=hsv --set color.hue_degrees=[120,60] "
                        "--set color.saturation=1 -o " +
                        dir.file("direct.exr")),
            0);
  ASSERT_EQ(runFieldray("color " + dir.file("p.exr") +
                        " --set color.map=hsv --set color.hue_degrees=[120,60] "
                        "--set color.saturation=1 -o " +
                        dir.file("remap.exr")),
            0);

  // Compare the colour channels through the same reader.
  EXPECT_EQ(rgb(dir.file("direct.exr")), rgb(dir.file("remap.exr")));
  EXPECT_NE(rgb(dir.file("p.exr")), rgb(dir.file("remap.exr")));
}

TEST_F(CliTest, ColorTakesALookByNameAndIsQuietOnRequest) {
  // `--set color=paper` is the paper's look, as `render --set color=paper` renders it; `-q`
  // leaves stderr empty; a missing input says so, not "shorter than its header".
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.exr")), 0);
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q --set color=paper -o " +
                        dir.file("paper-direct.exr")),
            0);
  std::string err = "unset";
  ASSERT_EQ(runFieldray("color " + dir.file("p.exr") + " --set color=paper -q -o " +
                            dir.file("paper-remap.exr"),
                        &err),
            0);
  EXPECT_EQ(err, "");
  EXPECT_EQ(rgb(dir.file("paper-direct.exr")), rgb(dir.file("paper-remap.exr")));
  EXPECT_EQ(runFieldray("color " + dir.file("none.exr") + " -o " + dir.file("q.png"), &err), 2);
  EXPECT_NE(err.find("none.exr: no such file"), std::string::npos) << err;
}

TEST_F(CliTest, UsageErrors) {
  expectRejected("", {});
  expectRejected("render", {"scene"});
  expectRejected("render " + dir.file("s.json") + " --threads 0", {"threads"});
  expectRejected("frobnicate", {});
}

TEST_F(CliTest, MissingAndMalformedSceneFiles) {
  expectRejected("render " + dir.file("none.json"), {"none.json", "cannot open"});
  test::writeText(dir.file("bad.json"), "{\"field\": ");
  expectRejected("render " + dir.file("bad.json"), {"bad.json", "invalid JSON"});
}

TEST_F(CliTest, BadSceneValuesNameTheirPath) {
  json s = constantScene();
  s["model"]["gamma"] = "five";
  write(s);
  expectRejected("render " + dir.file("s.json"), {"s.json", "model.gamma"});
  s = constantScene();
  s["camera"]["fovy"] = 30;  // a misspelt key
  write(s);
  expectRejected("render " + dir.file("s.json"), {"s.json", "camera.fovy", "unknown key"});
  write(constantScene());
  // A key `--set` gave is named as the user typed it, with the assignment.
  expectRejected("render " + dir.file("s.json") + " --set model.tau=-1",
                 {"s.json", "model.tau", "(from --set model.tau=-1)"});
  // The assignment at fault, not the first: the exact key (the last if given twice), else the
  // deepest one holding the path.
  {
    std::string err;
    EXPECT_EQ(test::runFieldray("render " + dir.file("s.json") +
                                    " --set model.tau=2 --set model=5",
                                &err),
              2);
    EXPECT_NE(err.find("(from --set model=5)"), std::string::npos) << err;
    EXPECT_EQ(test::runFieldray("render " + dir.file("s.json") +
                                    " --set model.tau=2 --set model.gamma=1 --set model.gamma=-1",
                                &err),
              2);
    EXPECT_NE(err.find("(from --set model.gamma=-1)"), std::string::npos) << err;
    EXPECT_EQ(err.find("tau"), std::string::npos) << err;
  }
  // A typo gets the key it was likely meant to be; a key like no other gets none.
  expectRejected("render " + dir.file("s.json") + " --set model.tua=2",
                 {"model.tua", "unknown key (did you mean \"tau\"?) (from --set model.tua=2)"});
  expectRejected("render " + dir.file("s.json") + " --set model.zebra=2",
                 {"model.zebra", "unknown key", "(from --set model.zebra=2)"});
  expectRejected("sweep " + dir.file("s.json") +
                     " --set camera.fov=500 --set-grid model.tau=1,2 -o " + dir.file("g.png"),
                 {"camera.fov", "(from --set camera.fov=500)"});
  // A framing box must be a box.
  s = constantScene();
  s["camera"] = {{"view", "iso"}, {"box", {{1, 1, 1}, {0, 0, 0}}}};
  write(s);
  expectRejected("render " + dir.file("s.json"), {"camera.box", "at least min"});
  s["camera"] = {{"view", "iso"}, {"box", {{0, 0, 0}, {1, 1, 1}}}, {"frame", "extent"}};
  write(s);
  expectRejected("render " + dir.file("s.json"), {"camera.box", "not both"});
  // An error elsewhere in the scene names no assignment.
  s = constantScene();
  s["camera"]["fovy"] = 30;
  write(s);
  std::string err;
  EXPECT_EQ(runFieldray("render " + dir.file("s.json") + " --set model.tau=2 -o o.png", &err), 2);
  EXPECT_NE(err.find("camera.fovy"), std::string::npos) << err;
  EXPECT_EQ(err.find("--set"), std::string::npos) << err;
  write(constantScene());
}

// Inputs that crashed, hung or exited 1 before: each is now exit 2 with one line.
TEST_F(CliTest, HostileScenesExitTwo) {
  json s = constantScene();
  s["animation"] = {{"frames", 2}, {"keys", {{"model.tau", nullptr}}}};
  write(s);
  expectRejected("render " + dir.file("s.json"), {"s.json", "animation.keys.model.tau"});
  // A number beyond a double's range, in the file and in --set.
  test::writeText(
      dir.file("s.json"),
      constantScene().dump().replace(constantScene().dump().find("\"tau\":2"), 7, "\"tau\":1e309"));
  expectRejected("render " + dir.file("s.json"), {"s.json", "invalid JSON"});
  write(constantScene());
  expectRejected("render " + dir.file("s.json") + " --set model.tau=1e309", {"model.tau"});
  // An eye within 1e-8 of its target used to spin forever in the lattice march.
  s = constantScene();
  s["camera"]["eye"] = {1.5, 1.5, 1e-8};
  s["camera"]["target"] = {1.5, 1.5, 0};
  write(s);
  expectRejected("render " + dir.file("s.json"), {"s.json", "camera", "coincide"});
  // 10,000 nested arrays (overflowed the stack inside nlohmann-json), in a file and in --set.
  test::writeText(dir.file("deep.json"), std::string(10000, '[') + std::string(10000, ']'));
  expectRejected("render " + dir.file("deep.json"), {"deep.json", "nested deeper"});
  expectRejected("render " + dir.file("s.json") + " --set model.tau=" + std::string(5000, '['),
                 {"nested deeper"});
  // A spacing whose extent overflows, and one that underflows to a singular map.
  for (double spacing : {1e308, 1e-320}) {
    s = constantScene();
    s["field"]["spacing"] = spacing;
    write(s);
    expectRejected("render " + dir.file("s.json"), {"c.raw", "field"});
  }
}

TEST_F(CliTest, BadDataFiles) {
  json s = constantScene();
  s["field"]["dims"] = {5, 4, 4};  // the file is 4×4×4 float32
  write(s);
  expectRejected("render " + dir.file("s.json"), {"c.raw", "field.dims", "256 bytes"});
  s = constantScene();
  s["field"]["file"] = "missing.raw";
  write(s);
  expectRejected("render " + dir.file("s.json"), {"missing.raw", "field.file"});
  test::writeText(dir.file("junk.vdb"), "not a vdb at all");
  s = constantScene();
  s["field"] = {{"type", "vdb"}, {"file", "junk.vdb"}};
  write(s);
  expectRejected("render " + dir.file("s.json"), {"junk.vdb", "field.file"});
}

TEST_F(CliTest, BadVdbGrids) {
  openvdb::initialize();
  auto vectors = openvdb::Vec3SGrid::create();
  vectors->setName("velocity");
  vectors->tree().setValue(openvdb::Coord(1, 2, 3), openvdb::Vec3s(1, 0, 0));
  auto empty = openvdb::FloatGrid::create();
  empty->setName("empty");
  openvdb::io::File(dir.file("g.vdb")).write({vectors, empty});
  json s = constantScene();
  s["field"] = {{"type", "vdb"}, {"file", "g.vdb"}, {"grid", "nope"}};
  write(s);
  expectRejected("render " + dir.file("s.json"),
                 {"g.vdb", "field.grid", "no grid named \"nope\"", "velocity"});
  s["field"]["grid"] = "velocity";
  write(s);
  expectRejected("render " + dir.file("s.json"), {"g.vdb", "field.grid", "not float"});
  s["field"]["grid"] = "empty";
  write(s);
  expectRejected("render " + dir.file("s.json"), {"g.vdb", "field.grid", "no active voxels"});
}

TEST_F(CliTest, InfoDescribesScenesAndVdbFiles) {
  std::string err;
  EXPECT_EQ(runFieldray("info " + dir.file("s.json"), &err), 0) << err;
  EXPECT_EQ(runFieldray("info " + dir.file("c.raw"), &err), 2);  // raw needs a scene for its dims
  EXPECT_NE(err.find("unsupported format"), std::string::npos) << err;
  EXPECT_EQ(runFieldray("info " + dir.file("nothing.vdb"), &err), 2);
  test::writeText(
      dir.file("t.nrrd"),
      std::string("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n") +
          std::string("\x01\x02\x03\x04\x05\x06\x07\x08"));
  EXPECT_EQ(runFieldray("info " + dir.file("t.nrrd"), &err), 0) << err;
}

TEST_F(CliTest, BadOutputsLeaveNothingBehind) {
  expectRejected("render " + dir.file("s.json") + " -o " + dir.file("x.bmpx"),
                 {"x.bmpx", "unsupported"});
  expectRejected("render " + dir.file("s.json") + " -o " + dir.file("nodir/x.png"), {"nodir"});
  // An error during the render never touches an existing output.
  test::writeText(dir.file("keep.png"), "precious");
  json s = constantScene();
  s["field"]["file"] = "missing.raw";
  write(s);
  expectRejected("render " + dir.file("s.json") + " -o " + dir.file("keep.png"), {"missing.raw"});
  std::ifstream in(dir.file("keep.png"));
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "precious");
  for (const auto& entry : test::fs::directory_iterator(dir.file("")))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

// Writes are all or nothing, go through symbolic links, never replace a non-regular file, and
// a write cut short by a file-size limit is an error.
TEST_F(CliTest, OutputsAreAllOrNothing) {
  auto content = [&](const std::string& name) {
    std::ifstream in(dir.file(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  auto noTemps = [&] {
    for (const auto& entry : test::fs::directory_iterator(dir.file("")))
      EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  };
  // The second output cannot be written (a folder stands where the link points): the first,
  // which could, is not replaced either.
  test::writeText(dir.file("good.png"), "precious");
  test::fs::create_directory(dir.file("folder.png"));
  test::fs::create_symlink(dir.file("folder.png"), dir.file("link-to-folder.png"));
  expectRejected("render " + dir.file("s.json") + " -o " + dir.file("good.png") + " -o " +
                     dir.file("link-to-folder.png"),
                 {"link-to-folder.png"});
  EXPECT_EQ(content("good.png"), "precious");
  noTemps();
  // A symbolic link is written through: the link stays, its target gets the image.
  test::writeText(dir.file("real.png"), "old");
  test::fs::create_symlink(dir.file("real.png"), dir.file("link.png"));
  std::string err;
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -o " + dir.file("link.png"), &err), 0)
      << err;
  EXPECT_TRUE(test::fs::is_symlink(dir.file("link.png")));
  EXPECT_EQ(content("real.png").substr(1, 3), "PNG");
  // A file-size limit (ulimit -f, 4 KiB) below the EXR's size: exit 2, the old file kept.
  test::writeText(dir.file("big.exr"), "old");
  const std::string cmd = "bash -c 'ulimit -f 4; " + std::string(FIELDRAY_BINARY) + " render " +
                          dir.file("s.json") + " --set image.width=256 --set image.height=256" +
                          " -o " + dir.file("big.exr") + " 2>" + dir.file("err.txt") + "'";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2) << content("err.txt");
  EXPECT_EQ(content("big.exr"), "old");
  EXPECT_NE(content("err.txt").find("big.exr"), std::string::npos) << content("err.txt");
  noTemps();
  // A directory or /dev/zero given as the scene.
  expectRejected("render " + dir.file("folder.png"), {"directory"});
  expectRejected("render /dev/zero -o " + dir.file("z.png"), {"/dev/zero"});
}

TEST_F(CliTest, ColorRejectsNonPropertyImages) {
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.png")), 0);
  std::string err;
  EXPECT_EQ(runFieldray("color " + dir.file("p.png") + " -o " + dir.file("q.png"), &err), 2);
  EXPECT_NE(err.find("not a property image"), std::string::npos) << err;
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.exr")), 0);
  EXPECT_EQ(runFieldray("color " + dir.file("p.exr") + " --set model.tau=2 -o " + dir.file("q.png"),
                        &err),
            2);
}

TEST(RealData, SmokeVdbRendersAndInfoDescribesIt) {
  const std::string smoke = test::sharedData("vdb/smoke.vdb");
  if (smoke.empty()) GTEST_SKIP() << "../shared/data is absent";
  TempDir dir;
  json s = {{"field", {{"type", "vdb"}, {"file", smoke}, {"grid", "density"}}},
            {"image", {{"width", 64}, {"height", 64}}},
            {"model", {{"tau", 2}, {"gamma", 5}, {"step", 1}}}};
  test::writeText(dir.file("s.json"), s.dump());
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.exr")), 0);
  ImageMetadata meta;
  const PropertyImage img = readPropertyImage(dir.file("p.exr"), meta);
  int covered = 0;
  float maxM = 0;
  for (std::size_t i = 0; i < img.pixelCount(); ++i) {
    ASSERT_TRUE(std::isfinite(img.I[i]) && std::isfinite(img.C[i]));
    covered += img.A[i] > 0;
    maxM = std::max(maxM, img.M[i]);
  }
  EXPECT_GT(covered, 200);
  EXPECT_GT(maxM, 0.5f);  // the smoke's dense core (values up to 5.71 of range [1e-5, 5.71])
  std::string err;
  EXPECT_EQ(runFieldray("info " + smoke, &err), 0) << err;
}

TEST(RealData, LevelSetSphereBecomesAFogVolume) {
  const std::string sphere = test::sharedData("vdb/sphere.vdb");
  if (sphere.empty()) GTEST_SKIP() << "../shared/data is absent";
  TempDir dir;
  json s = {{"field", {{"type", "vdb"}, {"file", sphere}}},
            {"camera", {{"projection", "orthographic"}, {"eye", {0, 0, 3}}, {"height", 1.2}}},
            {"image", {{"width", 33}, {"height", 33}}},
            {"model", {{"tau", 2}, {"gamma", 1}, {"step", 1}}}};
  test::writeText(dir.file("s.json"), s.dump());
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.exr")), 0);
  ImageMetadata meta;
  const PropertyImage img = readPropertyImage(dir.file("p.exr"), meta);
  // The fog volume is 1 inside the sphere: the centre ray sees the peak, the corners nothing.
  EXPECT_FLOAT_EQ(img.M[16 * 33 + 16], 1.0f);
  EXPECT_EQ(img.M[0], 0.0f);
  EXPECT_GT(img.A[16 * 33 + 16], img.A[16 * 33 + 4]);
}

}  // namespace
}  // namespace fieldray
