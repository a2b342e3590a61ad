// The first hour of a new user: `fieldray render FILE` (a quick look at a field
// file, the framing camera, --size, --view, --save-scene), warnings, messages and info.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fieldray/field/field_info.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/io/vdb/vdb_module.h"
#include "fieldray/util/plugin_module.h"
#include "mesh_util.h"
#include "segy_util.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::runFieldray;
using test::TempDir;

/// A legacy VTK STRUCTURED_POINTS file of nx × ny × nz samples of v(i, j, k), ASCII.
template <class Fn>
void writeVtkGrid(const std::string& path, int nx, int ny, int nz, Fn v) {
  std::ostringstream s;
  s << "# vtk DataFile Version 3.0\nthin\nASCII\nDATASET STRUCTURED_POINTS\n"
    << "DIMENSIONS " << nx << " " << ny << " " << nz << "\nORIGIN 0 0 0\nSPACING 1 1 1\n"
    << "POINT_DATA " << nx * ny * nz << "\nSCALARS v float 1\nLOOKUP_TABLE default\n";
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) s << v(i, j, k) << "\n";
  test::writeText(path, s.str());
}

double coveredShare(const std::string& exr) {
  ImageMetadata meta;
  const PropertyImage img = readPropertyImage(exr, meta);
  std::size_t covered = 0;
  for (float a : img.A) covered += a > 0;
  return double(covered) / img.pixelCount();
}

TEST(QuickLook, AFieldFileRendersFramedOnItsBroadestSide) {
  TempDir dir;
  // 9 × 5 × 41: long along z, thin along y. Seen end-on (the old default, down −z) it filled
  // a few per cent of the image; framed on its broadest side (x–z) it spans the height.
  writeVtkGrid(dir.file("thin.vtk"), 9, 5, 41,
               [](int i, int, int k) { return 1 + 0.01 * (i + k); });
  std::string err;
  ASSERT_EQ(runFieldray("render " + dir.file("thin.vtk") + " -o " + dir.file("q.exr") +
                            " --size 64x64 --save-scene " + dir.file("q.json"),
                        &err),
            0)
      << err;
  EXPECT_NE(err.find("fieldray: wrote " + dir.file("q.exr")), std::string::npos) << err;
  const double share = coveredShare(dir.file("q.exr"));
  EXPECT_GT(share, 0.15) << "9/41 of the width, 95% of the height";
  // The saved scene is the whole scene: rendering it gives the same image.
  ASSERT_EQ(runFieldray("render " + dir.file("q.json") + " -q -o " + dir.file("again.exr")), 0);
  ImageMetadata m1, m2;
  const PropertyImage a = readPropertyImage(dir.file("q.exr"), m1);
  const PropertyImage b = readPropertyImage(dir.file("again.exr"), m2);
  EXPECT_EQ(a.width, 64);
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.M, b.M);
  EXPECT_EQ(test::metadataValue(m1, "fieldray:color"), test::metadataValue(m2, "fieldray:color"));
  // ... with every default choice spelled out for the user to edit.
  const nlohmann::json saved = nlohmann::json::parse(test::readText(dir.file("q.json")));
  for (const char* key : {"eye", "target", "up", "fov"})
    EXPECT_TRUE(saved["camera"].contains(key)) << "camera." << key << " in " << saved.dump();
  EXPECT_FALSE(saved["camera"].contains("view")) << "the camera as placed";
  for (const char* key : {"tau", "gamma", "step"}) EXPECT_TRUE(saved["model"].contains(key)) << key;
  ASSERT_EQ(saved["field"]["range"].size(), 2u);  // the data's float32 min and max
  EXPECT_NEAR(saved["field"]["range"][0].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(saved["field"]["range"][1].get<double>(), 1.0 + 0.01 * (8 + 40), 1e-6);
  EXPECT_EQ(saved["image"], nlohmann::json({{"width", 64}, {"height", 64}}));
  for (const char* channel : {"hue", "saturation", "value"})
    EXPECT_TRUE(saved["color"][channel].contains("range"))
        << "the automatic look's " << channel << " range: " << saved["color"].dump();
  // Every named view frames the field too.
  for (const char* view : {"front", "back", "left", "right", "top", "bottom", "iso"}) {
    ASSERT_EQ(runFieldray("render " + dir.file("thin.vtk") + " -q -o " + dir.file("v.exr") +
                          " --size 48x32 --view " + view),
              0)
        << view;
    EXPECT_GT(coveredShare(dir.file("v.exr")), 0.02) << view;
  }
  EXPECT_GT(coveredShare(dir.file("v.exr")), 0.1) << "iso";
}

TEST(QuickLook, ALongFieldGetsAWideImageUnlessASizeIsGiven) {
  // 10:1 along x: framed in a square image it filled 12 % of the height; the quick look's
  // image follows the silhouette (up to 3:1) with about the same pixel count.
  TempDir dir;
  writeVtkGrid(dir.file("pipe.vtk"), 61, 7, 7, [](int, int j, int k) {
    return std::exp(-((j - 3.0) * (j - 3.0) + (k - 3.0) * (k - 3.0)) / 6);
  });
  ASSERT_EQ(runFieldray("render " + dir.file("pipe.vtk") + " -q -o " + dir.file("p.exr") +
                        " --save-scene " + dir.file("p.json")),
            0);
  const nlohmann::json saved = nlohmann::json::parse(test::readText(dir.file("p.json")));
  const int w = saved["image"]["width"], h = saved["image"]["height"];
  EXPECT_GE(double(w) / h, 2.5) << saved["image"].dump();
  EXPECT_NEAR(double(w) * h, 512.0 * 512.0, 0.02 * 512 * 512);
  EXPECT_GT(coveredShare(dir.file("p.exr")), 0.2);
  // --size is kept as given.
  ASSERT_EQ(runFieldray("render " + dir.file("pipe.vtk") + " -q -o " + dir.file("s.exr") +
                        " --size 64x64 --save-scene " + dir.file("s.json")),
            0);
  EXPECT_EQ(nlohmann::json::parse(test::readText(dir.file("s.json")))["image"],
            nlohmann::json({{"width", 64}, {"height", 64}}));
}

TEST(QuickLook, ALevelSetShowsItsSurface) {
  // A level set's fog (1 inside, a ramp across the inner band) seen as an emitter is a flat
  // disc; its quick look is the surface where the fog crosses one half, lit.
  TempDir dir;
  openvdb::initialize();
  auto sphere =
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(1.0f, openvdb::Vec3f(0), 0.05f);
  sphere->setName("surface");
  openvdb::io::File(dir.file("ball.vdb")).write({sphere});
  ASSERT_EQ(runFieldray("render " + dir.file("ball.vdb") + " -q --size 48x48 -o " +
                        dir.file("b.png") + " --save-scene " + dir.file("b.json")),
            0);
  const nlohmann::json saved = nlohmann::json::parse(test::readText(dir.file("b.json")));
  EXPECT_EQ(saved["mode"], "threshold") << saved.dump();
  EXPECT_EQ(saved["threshold"]["value"], 0.5);
  // A fog volume keeps the emitter.
  auto fog = openvdb::FloatGrid::create(0.0f);
  fog->tree().setValue(openvdb::Coord(0, 0, 0), 1.0f);
  fog->tree().setValue(openvdb::Coord(3, 1, 2), 0.5f);
  openvdb::io::File(dir.file("fog.vdb")).write({fog});
  ASSERT_EQ(runFieldray("render " + dir.file("fog.vdb") + " -q --size 48x48 -o " +
                        dir.file("f.png") + " --save-scene " + dir.file("f.json")),
            0);
  EXPECT_FALSE(nlohmann::json::parse(test::readText(dir.file("f.json"))).contains("mode"));
}

TEST(QuickLook, AThresholdSurfaceIsFramedOnItself) {
  // A faint fog over 41³ with a ball (radius 5) crossing 0.5 near one corner: framed as the
  // emitter's extent, the surface was a small disc off-centre; framed on what the surface
  // shows, it fills the frame about its centre.
  TempDir dir;
  writeVtkGrid(dir.file("ball.vtk"), 41, 41, 41, [](int i, int j, int k) {
    const double r2 = (i - 8.0) * (i - 8.0) + (j - 30.0) * (j - 30.0) + (k - 10.0) * (k - 10.0);
    return 0.1 + std::exp(-r2 / 36);
  });
  ASSERT_EQ(runFieldray("render " + dir.file("ball.vtk") + " -q --size 64x64 -o " +
                        dir.file("t.exr") + " --set mode=threshold --set threshold.value=0.5"),
            0);
  auto in = OIIO::ImageInput::open(dir.file("t.exr"));
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  const int a = spec.channelindex("A"), w = spec.width, h = spec.height;
  ASSERT_GE(a, 0);
  std::vector<float> A(std::size_t(w) * h);
  ASSERT_TRUE(in->read_image(0, 0, a, a + 1, OIIO::TypeDesc::FLOAT, A.data()));
  double covered = 0, cx = 0, cy = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (A[std::size_t(y) * w + x] > 0) covered += 1, cx += x + 0.5, cy += y + 0.5;
  ASSERT_GT(covered, 0);
  EXPECT_GT(covered / (w * h), 0.3) << "the disc fills the frame";
  EXPECT_NEAR(cx / covered, 32, 3);
  EXPECT_NEAR(cy / covered, 32, 3);
}

TEST(QuickLook, ALeftHandedSpaceIsNotDrawnAsItsMirrorImage) {
  // One raw block under two NRRD headers: a 3D-right-handed space and a 3D-left-handed one.
  // The same coordinates in a left-handed frame are the mirror image of the right-handed
  // world, so the left-handed picture is the right-handed one mirrored across the image's x
  // (and its coordinates stay as written: a mesh or clip in them still lines up).
  TempDir dir;
  test::writeRawFloat(dir.file("v.raw"), 12, 10, 8, [](int i, int j, int k) {
    return float(std::exp(-((i - 3) * (i - 3) + (j - 6) * (j - 6) + (k - 4) * (k - 4)) / 3.0) +
                 0.5 * std::exp(-((i - 9) * (i - 9) + (j - 3) * (j - 3)) / 2.0));
  });
  PropertyImage images[2];
  const char* spaces[2] = {"3D-right-handed", "3D-left-handed"};
  for (int s = 0; s < 2; ++s) {
    test::writeText(dir.file("v.nhdr"),
                    std::string("NRRD0004\ntype: float\ndimension: 3\nsizes: 12 10 8\n"
                                "endian: little\nencoding: raw\nspace: ") +
                        spaces[s] +
                        "\nspace directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (0,0,0)\n"
                        "data file: v.raw\n");
    test::writeText(dir.file("s.json"),
                    R"({"field": {"type": "nrrd", "file": "v.nhdr"},
                        "camera": {"eye": [0.3, 0.2, 2], "target": [0, 0, 0], "fov": 40},
                        "image": {"width": 40, "height": 30}})");
    ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("m.exr")), 0);
    ImageMetadata meta;
    images[s] = readPropertyImage(dir.file("m.exr"), meta);
  }
  const PropertyImage &right = images[0], &left = images[1];
  double mirroredDiff = 0, asIsDiff = 0;
  for (int y = 0; y < right.height; ++y)
    for (int x = 0; x < right.width; ++x) {
      const std::size_t at = std::size_t(y) * right.width;
      mirroredDiff = std::max(mirroredDiff,
                              double(std::abs(left.M[at + x] - right.M[at + right.width - 1 - x])));
      asIsDiff = std::max(asIsDiff, double(std::abs(left.M[at + x] - right.M[at + x])));
    }
  EXPECT_LT(mirroredDiff, 1e-4);
  EXPECT_GT(asIsDiff, 0.1) << "the field is not symmetric: the mirror shows";
  EXPECT_NE(test::infoOf(dir, dir.file("v.nhdr")).find("3D-left-handed"), std::string::npos);
}

TEST(QuickLook, SpacingsFarApartAreRefusedWithTheReasonNotRenderedForMinutes) {
  // [1e-5, 1, 1e4]: the step (half the smallest side) is 3e-11 of the diagonal, so a 24² render
  // and `info` on the scene ran past a minute. Refused at once, naming model.step and why.
  TempDir dir;
  test::writeRawFloat(dir.file("a.raw"), 16, 16, 16,
                      [](int i, int j, int k) { return float(1 + 0.1 * (i + j + k)); });
  const std::string field =
      R"("field": {"type": "raw", "file": "a.raw", "dims": [16, 16, 16], "dtype": "float32", )";
  test::writeText(
      dir.file("far.json"),
      "{" + field + R"("spacing": [1e-5, 1, 1e4]}, "image": {"width": 24, "height": 24}})");
  for (const char* command : {"render", "info"}) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string err;
    EXPECT_EQ(runFieldray(std::string(command) + " " + dir.file("far.json") +
                              (std::string(command) == "render" ? " -o " + dir.file("f.png") : ""),
                          &err),
              2)
        << command;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5);
    EXPECT_NE(err.find("model.step"), std::string::npos) << err;
    EXPECT_NE(err.find("1e+09 times"), std::string::npos) << err;
  }
  // A sparse VDB skips its empty space, so the bound is per voxel: converted with
  // --spacing 1,1,1e6, one voxel would take 2e6 samples.
  test::writeText(dir.file("plain.json"), "{" + field + R"("spacing": 1}})");
  ASSERT_EQ(runFieldray("convert " + dir.file("plain.json") + " " + dir.file("long.vdb") +
                        " --spacing 1,1,1e6"),
            0);
  std::string err;
  EXPECT_EQ(runFieldray("render " + dir.file("long.vdb") + " -o " + dir.file("l.png"), &err), 2);
  EXPECT_NE(err.find("one voxel"), std::string::npos) << err;
  // Spacings 100 apart render as before.
  test::writeText(
      dir.file("near.json"),
      "{" + field + R"("spacing": [0.1, 1, 10]}, "image": {"width": 24, "height": 24}})");
  EXPECT_EQ(runFieldray("render " + dir.file("near.json") + " -q -o " + dir.file("n.png")), 0);
}

TEST(QuickLook, AnOrthographicFramingCameraKeepsAGivenHeight) {
  // camera.height with a view was read and silently dropped: the fit's height won.
  TempDir dir;
  writeVtkGrid(dir.file("g.vtk"), 9, 9, 9, [](int i, int j, int k) { return 1.0 + i + j + k; });
  for (double height : {0.5, 3.0}) {
    ASSERT_EQ(runFieldray("render " + dir.file("g.vtk") + " -q --size 32x32 -o " +
                          dir.file("g.png") + " --set 'camera={\"view\":\"front\",\"projection\":" +
                          "\"orthographic\",\"height\":" + std::to_string(height) +
                          "}' --save-scene " + dir.file("g.json")),
              0);
    const nlohmann::json saved = nlohmann::json::parse(test::readText(dir.file("g.json")));
    EXPECT_EQ(saved["camera"]["height"].get<double>(), height);
  }
}

TEST(QuickLook, ASignedAmplitudeIsSeenByItsMagnitude) {
  // A dipole: +1 lobe at i = 4, −1 lobe at i = 16. The peak of the raw values shows only the
  // positive lobe; the quick look renders |v| (field.value auto), so both lobes peak at 1.
  TempDir dir;
  const auto lobe = [](int i, int j, int k, int c) {
    return std::exp(-((i - c) * (i - c) + (j - 5.0) * (j - 5.0) + (k - 5.0) * (k - 5.0)) / 4);
  };
  writeVtkGrid(dir.file("dipole.vtk"), 21, 11, 11,
               [&](int i, int j, int k) { return lobe(i, j, k, 4) - lobe(i, j, k, 16); });
  ASSERT_EQ(runFieldray("render " + dir.file("dipole.vtk") + " -q --size 84x44 --view front -o " +
                        dir.file("d.exr") + " --save-scene " + dir.file("d.json")),
            0);
  ImageMetadata meta;
  const PropertyImage img = readPropertyImage(dir.file("d.exr"), meta);
  EXPECT_EQ(test::metadataValue(meta, "fieldray:field_name"), "|v|");
  float left = 0, right = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      float& side = x < img.width / 2 ? left : right;
      side = std::max(side, img.M[std::size_t(y) * img.width + x]);
    }
  EXPECT_NEAR(left, right, 0.02) << "both lobes peak alike";
  EXPECT_GT(left, 0.9);
  const nlohmann::json saved = nlohmann::json::parse(test::readText(dir.file("d.json")));
  EXPECT_EQ(saved["field"]["value"], "auto");
  EXPECT_GE(saved["field"]["range"][0].get<double>(), 0) << "the range of |v|";
  // Hounsfield units are an offset scale (air −1000), not an amplitude; nor are a few small
  // negatives beside large positives: the raw values.
  FieldInfo hu;
  hu.units = "HU";
  EXPECT_FALSE(signedAmplitude(-1000, 3000, hu));
  EXPECT_FALSE(signedAmplitude(-3, 1500, FieldInfo{}));
  EXPECT_TRUE(signedAmplitude(-0.5, 1, FieldInfo{}));
  EXPECT_FALSE(signedAmplitude(0, 1, FieldInfo{}));
  // Given, field.value wins: raw shows the positive lobe only; abs on a positive field is it.
  ASSERT_EQ(runFieldray("render " + dir.file("dipole.vtk") + " -q --size 84x44 --view front -o " +
                        dir.file("raw.exr") + " --set field.value=raw"),
            0);
  const PropertyImage raw = readPropertyImage(dir.file("raw.exr"), meta);
  float rawLeft = 0, rawRight = 0;
  for (int y = 0; y < raw.height; ++y)
    for (int x = 0; x < raw.width; ++x) {
      float& side = x < raw.width / 2 ? rawLeft : rawRight;
      side = std::max(side, raw.M[std::size_t(y) * raw.width + x]);
    }
  EXPECT_GT(std::abs(rawLeft - rawRight), 0.4);
  std::string err;
  EXPECT_EQ(runFieldray("render " + dir.file("dipole.vtk") + " -q -o " + dir.file("e.png") +
                            " --set field.value=envelope",
                        &err),
            2);
  EXPECT_NE(err.find("field.value"), std::string::npos) << err;
}

TEST(QuickLook, SaveSceneNeverOverwritesTheInputAndWritesThroughLinks) {
  TempDir dir;
  const std::string scene = dir.file("s.json");
  const std::string text =
      R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}]},
          "image": {"width": 8, "height": 8}})";
  test::writeText(scene, text);
  const std::string render = "render " + scene + " -q -o " + dir.file("o.png") + " --save-scene ";
  test::expectRejected(render + scene, {"s.json", "would overwrite"});
  EXPECT_EQ(test::readText(scene), text);
  test::expectRejected(render + "''", {"--save-scene", "needs a file name"});
  ASSERT_EQ(::mkfifo(dir.file("fifo.json").c_str(), 0600), 0);
  test::expectRejected(render + dir.file("fifo.json"), {"fifo.json", "not a regular file"});
  // Through a link, as -o writes: the link stays a link, its target gets the scene.
  test::writeText(dir.file("real.json"), "{}");
  test::fs::create_symlink(dir.file("real.json"), dir.file("link.json"));
  ASSERT_EQ(test::runFieldray(render + dir.file("link.json")), 0);
  EXPECT_TRUE(test::fs::is_symlink(dir.file("link.json")));
  EXPECT_NE(test::readText(dir.file("real.json")).find("\"camera\""), std::string::npos);
}

TEST(QuickLook, BadShorthandsAreOneLineErrors) {
  TempDir dir;
  writeVtkGrid(dir.file("g.vtk"), 3, 3, 3, [](int i, int, int) { return double(i); });
  std::string err;
  EXPECT_EQ(
      runFieldray("render " + dir.file("g.vtk") + " -o " + dir.file("x.png") + " --size 64", &err),
      2);
  EXPECT_NE(err.find("--size: expected WxH"), std::string::npos) << err;
  EXPECT_EQ(
      runFieldray("render " + dir.file("g.vtk") + " -o " + dir.file("x.png") + " --view sideways",
                  &err),
      2);
  EXPECT_NE(err.find("camera.view"), std::string::npos) << err;
  // A hexadecimal zoom (strtod reads 0x10 as 16) is no magnification a user types.
  for (const char* zoom : {"0x10", "inf", "nan", "2x", "''"}) {
    EXPECT_EQ(
        runFieldray("render " + dir.file("g.vtk") + " -o " + dir.file("x.png") + " --zoom " + zoom,
                    &err),
        2)
        << zoom;
    EXPECT_NE(err.find("--zoom"), std::string::npos) << err;
  }
  for (const char* option : {"--size", "--view"}) {  // given empty: an error, not left out
    EXPECT_EQ(runFieldray(
                  "render " + dir.file("g.vtk") + " -o " + dir.file("x.png") + " " + option + " ''",
                  &err),
              2)
        << option;
    EXPECT_NE(err.find(std::string(option) + ": an empty value"), std::string::npos) << err;
  }
  EXPECT_EQ(runFieldray("render " + dir.file("") + " -o " + dir.file("x.png"), &err), 2);
  EXPECT_FALSE(test::fs::exists(dir.file("x.png")));
}

// A file that is neither a scene nor a data file says what it is, not "invalid JSON".
TEST(QuickLook, ASurfaceMeshOrAnotherFileIsNamedForWhatItIs) {
  TempDir dir;
  test::writeText(dir.file("bunny.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  test::writeText(dir.file("MANIFEST.tsv"), "file\tsize\nsmoke.vdb\t123\n");
  test::expectRejected("render " + dir.file("bunny.obj") + " -o " + dir.file("x.png"),
                       {"bunny.obj", "surface mesh", "bounds"});
  test::expectRejected("render " + dir.file("MANIFEST.tsv") + " -o " + dir.file("x.png"),
                       {"MANIFEST.tsv", "neither a scene", ".vdb"});
  // A scene by its content still renders whatever its name.
  test::writeText(dir.file("scene.txt"),
                  R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}]},
                      "image": {"width": 16, "height": 16}})");
  EXPECT_EQ(runFieldray("render " + dir.file("scene.txt") + " -q -o " + dir.file("x.png")), 0);
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

// Settings that leave the image empty are reported on stderr (exit still 0).
TEST(Warnings, ClipPlanesBoundsAndEmptyImagesAreReported) {
  TempDir dir;
  test::writeRawFloat(dir.file("c.raw"), 4, 4, 4, [](int, int, int) { return 0.6; });
  nlohmann::json scene = {{"field",
                           {{"type", "raw"},
                            {"file", "c.raw"},
                            {"dims", {4, 4, 4}},
                            {"dtype", "float32"},
                            {"range", {0, 1}}}},
                          {"image", {{"width", 16}, {"height", 16}}}};
  auto run = [&](const nlohmann::json& s) {
    test::writeText(dir.file("s.json"), s.dump());
    std::string err;
    EXPECT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("o.png"), &err), 0)
        << err;
    return err;
  };
  EXPECT_EQ(run(scene), "") << "a good scene warns of nothing";
  nlohmann::json clipped = scene;
  // The clip point is in data coordinates (0 … 3); this one keeps x < -5 only.
  clipped["clip"] = {{{"point", {-5, 0, 0}}, {"normal", {1, 0, 0}}}};
  std::string err = run(clipped);
  EXPECT_NE(err.find("fieldray: warning: " + dir.file("s.json") +
                     ": clip[0]: the plane removes the whole extent"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("no pixel sees any density"), std::string::npos) << err;
  nlohmann::json bounded = scene;
  test::writeObj(dir.file("far.obj"), test::icosphere(Vec3d(100, 100, 100), 1, 1));
  bounded["bounds"] = {{{"mesh", "far.obj"}}};
  err = run(bounded);
  EXPECT_NE(err.find("bounds[0].mesh: the mesh does not overlap the field's extent"),
            std::string::npos)
      << err;
  // A threshold the values (a ramp 0 … 3) never cross; one they do draws without a warning.
  test::writeRawFloat(dir.file("ramp.raw"), 4, 4, 4, [](int i, int, int) { return double(i); });
  nlohmann::json threshold = scene;
  threshold["field"]["file"] = "ramp.raw";
  threshold["mode"] = "threshold";
  threshold["threshold"] = {{"value", 5}};
  err = run(threshold);
  EXPECT_NE(err.find("threshold: the value 5 is not crossed by the field's values, which span "
                     "[0, 3] as read: the image is empty"),
            std::string::npos)
      << err;
  threshold["threshold"] = {{"window", {-2, -1}}};
  EXPECT_NE(run(threshold).find("the window [-2, -1] is not crossed"), std::string::npos);
  threshold["threshold"] = {{"value", 1.5}};
  EXPECT_EQ(run(threshold), "");
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

std::string errorOf(const std::string& args) {
  std::string err;
  EXPECT_EQ(runFieldray(args, &err), 2) << args;
  EXPECT_EQ(err.rfind("fieldray: error: ", 0), 0u) << err;
  return err;
}

TEST(Messages, UnknownCommandsAndReversedFramesSayWhatWasMeant) {
  EXPECT_NE(errorOf("rendr x.json").find("unknown command \"rendr\" (did you mean \"render\"?)"),
            std::string::npos);
  EXPECT_NE(errorOf("colour x.exr").find("did you mean \"color\"?"), std::string::npos);
  EXPECT_EQ(errorOf("frobnicate").find("did you mean"), std::string::npos);
  TempDir dir;
  test::writeText(dir.file("a.json"),
                  R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}]},
                      "image": {"width": 8, "height": 8}, "animation": {"frames": 6}})");
  EXPECT_NE(errorOf("render " + dir.file("a.json") + " --frames 5:3 -o " + dir.file("f.png"))
                .find("--frames 5:3: the first frame comes after the last (write 3:5)"),
            std::string::npos);
}

TEST(Info, SurfaceMeshesPropertyImagesAndFolders) {
  TempDir dir;
  test::writeObj(dir.file("ball.obj"), test::icosphere(Vec3d(1, 2, 3), 0.5, 2));
  const std::string out = dir.file("info.txt");
  ASSERT_EQ(
      std::system(
          (std::string(FIELDRAY_BINARY) + " info " + dir.file("ball.obj") + " > " + out).c_str()),
      0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("triangles     320"), std::string::npos) << text;
  EXPECT_NE(text.find("closed        yes"), std::string::npos) << text;
  test::writeText(dir.file("a.json"),
                  R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}]},
                      "image": {"width": 8, "height": 8}})");
  ASSERT_EQ(runFieldray("render " + dir.file("a.json") + " -q -o " + dir.file("p.exr")), 0);
  ASSERT_EQ(
      std::system(
          (std::string(FIELDRAY_BINARY) + " info " + dir.file("p.exr") + " > " + out).c_str()),
      0);
  std::ifstream in2(out);
  const std::string exr((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  EXPECT_NE(exr.find("property image, 8 x 8"), std::string::npos) << exr;
  EXPECT_NE(exr.find("channel M"), std::string::npos) << exr;
  EXPECT_NE(exr.find("fieldray:field_range"), std::string::npos) << exr;
  EXPECT_NE(errorOf("info " + dir.file("")).find("is a directory"), std::string::npos);
}

TEST(Info, EveryArrayOfAFieldBlockAndTheSeismicSurvey) {
  // A tet whose POINT_DATA is a FIELD block of two arrays (as vtk-data's CylinderLinear.vtk
  // holds velocity and vel_norm): both are listed, the first renders, as its magnitude.
  TempDir dir;
  test::writeText(dir.file("tet.vtk"), R"(# vtk DataFile Version 3.0
two arrays
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 4 double
0 0 0  1 0 0  0 1 0  0 0 1
CELLS 1 5
4 0 1 2 3
CELL_TYPES 1
10
POINT_DATA 4
FIELD FieldData 2
velocity 3 4 float
1 0 0  0 2 0  0 0 3  1 1 1
vel_norm 1 4 float
1 2 3 1.732
)");
  const std::string text = test::infoOf(dir, dir.file("tet.vtk"));
  EXPECT_NE(text.find("array         \"velocity\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"velocity\": point data, 3 components (its magnitude renders), range 1 3"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\"vel_norm\": point data, 1 component, range 1 3"), std::string::npos)
      << text;
  const std::string f3 = test::sharedData("seismic/f3.sgy");
  if (f3.empty()) GTEST_SKIP() << "../shared/data absent";
  const std::string survey = test::infoOf(dir, f3);
  // ../shared/data/SOURCES.md: 23 inlines (111-133) x 18 crosslines (875-892) x 75 samples
  // at 4 ms, format 3, inline sorted.
  EXPECT_NE(survey.find("inlines       111 - 133 (23)"), std::string::npos) << survey;
  EXPECT_NE(survey.find("crosslines    875 - 892 (18)"), std::string::npos) << survey;
  EXPECT_NE(survey.find("samples       75 per trace, format 3"), std::string::npos) << survey;
  EXPECT_NE(survey.find("sorting       inline"), std::string::npos) << survey;
  EXPECT_NE(survey.find("interval      4000 us = 4 ms"), std::string::npos) << survey;
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

// Clip planes and bounding meshes in either space: the same geometry given in data
// coordinates or in the fitted world renders the same image.
TEST(Spaces, ClipPlanesAndBoundsInDataOrFittedCoordinatesAgree) {
  TempDir dir;
  test::writeRawFloat(dir.file("c.raw"), 4, 4, 4,
                      [](int i, int j, int k) { return 0.2 * (i + j + k); });
  test::writeObj(dir.file("data.obj"), test::icosphere(Vec3d(1.5, 1.5, 1.5), 1.2, 2));
  test::writeObj(dir.file("fitted.obj"), test::icosphere(Vec3d(0, 0, 0), 0.4, 2));
  // The extent [0, 3]³ fits to [-0.5, 0.5]³: fitted = (data − 1.5) / 3.
  auto scene = [&](const char* space, const Vec3d& clipPoint, const char* mesh) {
    return nlohmann::json{
        {"field", {{"type", "raw"}, {"file", "c.raw"}, {"dims", {4, 4, 4}}, {"dtype", "float32"}}},
        {"image", {{"width", 24}, {"height", 24}}},
        {"camera", {{"view", "iso"}}},
        {"clip",
         {{{"point", {clipPoint.x(), clipPoint.y(), clipPoint.z()}},
           {"normal", {1, 0, 0}},
           {"space", space}}}},
        {"bounds", {{{"mesh", mesh}, {"space", space}}}}};
  };
  auto render = [&](const nlohmann::json& s, const std::string& name) {
    test::writeText(dir.file(name + ".json"), s.dump());
    EXPECT_EQ(
        runFieldray("render " + dir.file(name + ".json") + " -q -o " + dir.file(name + ".exr")), 0);
    ImageMetadata meta;
    return readPropertyImage(dir.file(name + ".exr"), meta);
  };
  const PropertyImage data = render(scene("data", Vec3d(2, 0, 0), "data.obj"), "d");
  const PropertyImage fitted = render(scene("fitted", Vec3d(0.5 / 3, 0, 0), "fitted.obj"), "f");
  std::size_t covered = 0;
  for (std::size_t i = 0; i < data.pixelCount(); ++i) {
    EXPECT_NEAR(data.A[i], fitted.A[i], 1e-5) << i;
    covered += data.A[i] > 0;
  }
  EXPECT_GT(covered, 50u);
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

// --set-grid splits values at the commas outside brackets, braces and strings: arrays sweep.
TEST(Messages, SweepValuesMayBeArrays) {
  TempDir dir;
  test::writeText(dir.file("s.json"),
                  R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}]},
                      "mode": "xray", "image": {"width": 10, "height": 8}})");
  std::string err;
  ASSERT_EQ(runFieldray("sweep " + dir.file("s.json") +
                            " --set-grid 'field.range=[0,20],[0,5],[1,\"x,y\"]' -o " +
                            dir.file("sheet.png"),
                        &err),
            2)
      << "the third value is not a range";
  EXPECT_NE(err.find("field.range"), std::string::npos) << err;
  ASSERT_EQ(
      runFieldray("sweep " + dir.file("s.json") +
                      " --set-grid 'field.range=[0,20],[0,5]' --set-grid model.tau=1,2,4 -o " +
                      dir.file("sheet.png"),
                  &err),
      0)
      << err;
  EXPECT_NE(err.find("fieldray: wrote " + dir.file("sheet.png")), std::string::npos) << err;
  // --size sets every tile's size: the sheet of 2 × 3 tiles grows with it.
  auto pngWidth = [](const std::string& path) {
    const std::string png = test::readText(path);
    unsigned w = 0;
    for (int b = 0; b < 4; ++b) w = (w << 8) | static_cast<unsigned char>(png.at(16 + b));
    return w;
  };
  const unsigned small = pngWidth(dir.file("sheet.png"));
  ASSERT_EQ(runFieldray("sweep " + dir.file("s.json") +
                            " --set-grid 'field.range=[0,20],[0,5]' --set-grid model.tau=1,2,4 "
                            "--size 40x32 -q -o " +
                            dir.file("big.png"),
                        &err),
            0)
      << err;
  EXPECT_EQ(err.find("wrote"), std::string::npos) << "-q: " << err;
  EXPECT_GE(pngWidth(dir.file("big.png")), small + 3 * 30) << "three tiles 30 pixels wider";
  EXPECT_EQ(errorOf("sweep " + dir.file("s.json") + " --set-grid 'field.range=[0,20' -o " +
                    dir.file("x.png"))
                .find("unbalanced brackets"),
            std::string("fieldray: error: --set-grid field.range: ").size());
}

/// Runs fieldray with the dynamic loader's log (LD_DEBUG=files) and says whether it loaded
/// the shared library `library`.
bool loadsLibrary(const std::string& args, const std::string& library) {
  ::setenv("LD_DEBUG", "files", 1);
  std::string err;
  const int rc = runFieldray(args, &err);
  ::unsetenv("LD_DEBUG");
  EXPECT_EQ(rc, 0) << args << "\n" << err.substr(0, 2000);
  return err.find(library) != std::string::npos;
}
bool loadsOpenImageIo(const std::string& args) { return loadsLibrary(args, "libOpenImageIO.so"); }
bool loadsOpenVdb(const std::string& args) { return loadsLibrary(args, "libopenvdb.so"); }

/// A 4³ float32 raw field and its scene, cube.raw and cube.json in `dir`.
void writeRawCube(const TempDir& dir) {
  test::writeRawFloat(dir.file("cube.raw"), 4, 4, 4, [](int i, int, int) { return 0.2 * i; });
  test::writeText(dir.file("cube.json"),
                  R"({"field": {"type": "raw", "file": "cube.raw", "dims": [4, 4, 4],)"
                  R"( "dtype": "float32"}})");
}

TEST(StartUp, AModuleAcceptsOnlyTheCoreOfItsOwnBuild) {
  // fieldray's types cross into the modules, so a module from another build or install must be
  // refused (plugin_module.h): the real VDB module, asked with another token, answers null, and
  // the loader says so; with this build's token it opens. A missing module names where it looked.
  auto ask = [](const char* token) {
    return [token](void* entry, const char* ownToken) {
      using Entry = const VdbModule* (*)(const char*);
      return static_cast<const void*>(reinterpret_cast<Entry>(entry)(token ? token : ownToken));
    };
  };
  try {
    openPluginModule(kVdbModuleFile, kVdbModuleEntry, ask("0.1.0-another-build"));
    ADD_FAILURE() << "a module of another build was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("libfieldray_vdb.so is from another fieldray build"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NE(openPluginModule(kVdbModuleFile, kVdbModuleEntry, ask(nullptr)), nullptr);
  try {
    openPluginModule("libfieldray_absent.so", kVdbModuleEntry, ask(nullptr));
    ADD_FAILURE() << "a missing module was opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot load the module libfieldray_absent.so"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("; not in /"), std::string::npos) << e.what();
  }
}

TEST(StartUp, OnlyCommandsThatTouchAVdbLoadOpenVdb) {
  // Item 7: libopenvdb (~69k symbols bound at load) lives behind the VDB module, opened by the
  // commands that read or write a VDB and by no other.
  TempDir dir;
  const std::string scene = std::string(FIELDRAY_SOURCE_DIR) + "/scenes/two-charges.json";
  const std::string small = " -q --set image.width=40 --set image.height=30";
  writeRawCube(dir);
  EXPECT_FALSE(loadsOpenVdb("--version"));
  EXPECT_FALSE(loadsOpenVdb("info " + scene));
  EXPECT_FALSE(loadsOpenVdb("render " + scene + small + " -o " + dir.file("a.png")));
  EXPECT_FALSE(
      loadsOpenVdb("render " + dir.file("cube.json") + small + " -o " + dir.file("r.png")));
  EXPECT_TRUE(loadsOpenVdb("convert " + dir.file("cube.json") + " " + dir.file("cube.vdb")));
  EXPECT_TRUE(loadsOpenVdb("info " + dir.file("cube.vdb")));
  EXPECT_TRUE(loadsOpenVdb("render " + dir.file("cube.vdb") + small + " -o " + dir.file("v.png")));
}

TEST(StartUp, OnlyTheCommandsThatNeedThemLoadAssimpTeemSegyioOrMicrohttpd) {
  // The readers module (readers_module.h) keeps assimp, teem, segyio and FFTW out of every
  // process that reads none of their formats; a file in any of them opens the module, whose
  // readers then give the file's contents. libmicrohttpd (the HTTP module, http_module.h) is
  // for `fieldray view` alone (the Viewer and Browser tests serve through it).
  TempDir dir;
  const std::string scene = std::string(FIELDRAY_SOURCE_DIR) + "/scenes/two-charges.json";
  const std::string small = " -q --set image.width=40 --set image.height=30";
  writeRawCube(dir);
  test::writeObj(dir.file("ball.obj"), test::icosphere(Vec3d(0, 0, 0), 1, 1));
  std::string shorts;
  for (int n = 0; n < 8; ++n) shorts += {char(0), char(n)};  // big-endian 0..7
  test::writeText(dir.file("c.nrrd"),
                  "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\n"
                  "encoding: raw\n\n" +
                      shorts);
  test::writeSegy(dir.file("c.sgy"), 2, 3, 4, [](int i, int j, int k) { return float(i + j + k); });
  const char* libraries[] = {"libassimp.so", "libteem.so", "libsegyio.so", "libfftw3.so",
                             "libmicrohttpd.so"};
  auto loaded = [&](const std::string& args) {
    std::string which;
    for (const char* library : libraries)
      if (loadsLibrary(args, library)) which += std::string(which.empty() ? "" : " ") + library;
    return which;
  };
  EXPECT_EQ(loaded("--version"), "");
  EXPECT_EQ(loaded("info " + scene), "");
  EXPECT_EQ(loaded("render " + scene + small + " -o " + dir.file("a.png")), "");
  EXPECT_EQ(loaded("render " + dir.file("cube.json") + small + " -o " + dir.file("r.png")), "");
  const std::string all = "libassimp.so libteem.so libsegyio.so libfftw3.so";  // one module
  EXPECT_EQ(loaded("info " + dir.file("ball.obj")), all);
  EXPECT_EQ(loaded("info " + dir.file("c.nrrd")), all);
  EXPECT_EQ(loaded("info " + dir.file("c.sgy")), all);
  int rc = 0;
  std::string out = test::stdoutOfFieldray("info " + dir.file("ball.obj"), rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("triangles     80"), std::string::npos) << out;
  out = test::stdoutOfFieldray("info " + dir.file("c.nrrd"), rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("dims          2 x 2 x 2"), std::string::npos) << out;
  EXPECT_NE(out.find("value range   0 7"), std::string::npos) << out;
  out = test::stdoutOfFieldray("info " + dir.file("c.sgy"), rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("3 x 2 x 4"), std::string::npos) << out;
}

TEST(StartUp, OnlyFormatsThatNeedOpenImageIoLoadItAndPngsAreExact) {
  // Item 7: the image module (OpenImageIO, ~250 libraries) stays unloaded unless a command
  // writes TIFF or JPEG or reads an image other than EXR (PNG and EXR are written, and EXR read,
  // by the core, through libpng and OpenEXR); the PNG holds exactly round(255 · clamp(R, G, B)) of the same render's EXR.
  TempDir dir;
  const std::string scene = std::string(FIELDRAY_SOURCE_DIR) + "/scenes/two-charges.json";
  const std::string small = " -q --set image.width=40 --set image.height=30";
  EXPECT_FALSE(loadsOpenImageIo("--version"));
  EXPECT_FALSE(loadsOpenImageIo("info " + scene));
  EXPECT_FALSE(loadsOpenImageIo("render " + scene + small + " -o " + dir.file("a.png")));
  EXPECT_FALSE(loadsOpenImageIo("render " + scene + small + " -o " + dir.file("a.exr")));
  EXPECT_TRUE(loadsOpenImageIo("render " + scene + small + " -o " + dir.file("a.tif")));
  // a property image is read through OpenEXR too: a re-map to PNG or EXR loads none of it
  EXPECT_FALSE(loadsOpenImageIo("color " + dir.file("a.exr") + " -o " + dir.file("c.png")));
  EXPECT_TRUE(loadsOpenImageIo("color " + dir.file("a.exr") + " -o " + dir.file("c.tif")));

  auto read = [](const std::string& path, int& channels) {
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << path;
    if (!in) return std::vector<float>();
    EXPECT_EQ(in->spec().width, 40);
    EXPECT_EQ(in->spec().height, 30);
    channels = in->spec().nchannels;
    std::vector<float> px(std::size_t(in->spec().image_pixels()) * channels);
    in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, px.data());
    return px;
  };
  int pngChannels = 0, exrChannels = 0;
  const std::vector<float> png = read(dir.file("a.png"), pngChannels);
  const std::vector<float> exr = read(dir.file("a.exr"), exrChannels);
  ASSERT_EQ(pngChannels, 3);
  ASSERT_GE(exrChannels, 8);
  int lit = 0;
  for (std::size_t i = 0; i < 40 * 30; ++i)
    for (int c = 0; c < 3; ++c) {
      const float want =
          std::lround(std::clamp(exr[i * exrChannels + c], 0.0f, 1.0f) * 255) / 255.0f;
      ASSERT_FLOAT_EQ(png[3 * i + c], want) << "pixel " << i << " channel " << c;
      lit += want > 0;
    }
  EXPECT_GT(lit, 300);  // not a black image
  // The PNG keeps the scene as text, as the EXR does.
  auto in = OIIO::ImageInput::open(dir.file("a.png"));
  ASSERT_TRUE(in);
  EXPECT_NE(in->spec().get_string_attribute("fieldray:scene").find("charges"), std::string::npos);
}

}  // namespace
}  // namespace fieldray
