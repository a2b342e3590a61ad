// Hostile input: each case feeds what once crashed, hung, exited 1 or left a file
// behind, and expects exit 2 with one `fieldray: error:` line naming the file and key — or,
// for a signal, that no staged output survives.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "fieldray/io/image/image_codec.h"
#include "fieldray/io/image/image_io.h"
#include "test_util.h"

// Under AddressSanitizer the address space is mostly shadow, so `ulimit -v` cannot bound it.
#if defined(__SANITIZE_ADDRESS__)
#define FIELDRAY_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FIELDRAY_TEST_ASAN 1
#endif
#endif

namespace fieldray {
namespace {

using test::expectRejected;
using test::runFieldray;
using test::TempDir;
using json = nlohmann::json;

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    test::writeRawFloat(dir.file("c.raw"), 4, 4, 4, [](int i, int, int) { return 0.2 * i; });
    scene = json::parse(R"({
      "field": {"type": "raw", "file": "c.raw", "dims": [4, 4, 4], "dtype": "float32"},
      "camera": {"projection": "orthographic", "eye": [0, 0, 3], "height": 1.5},
      "image": {"width": 8, "height": 8}
    })");
    write();
  }
  void write() { test::writeText(dir.file("s.json"), scene.dump()); }
  TempDir dir;
  json scene;
};

TEST_F(Hostile, ProjectionSwitchKeepsTheOtherProjectionsKey) {
  // The README says fov and height are both read: switching must not make one "unknown".
  scene["camera"]["fov"] = 30;
  write();
  for (const char* projection : {"perspective", "orthographic"}) {
    std::string err;
    EXPECT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("o.png") +
                              " --set camera.projection=" + projection,
                          &err),
              0)
        << err;
  }
}

TEST_F(Hostile, CamerasWhoseRaysCannotBeTracedAreRefused) {
  // An orthographic height of 1e300 or an eye at 1e19 tripped Embree's ray.valid() assertion
  // (SIGABRT, exit 134).
  const std::string render = "render " + dir.file("s.json") + " -q -o " + dir.file("o.png");
  expectRejected(render + " --set camera.height=1e300", {"s.json", "camera.height"});
  expectRejected(render + " --set camera.eye=[0,0,1e19]", {"s.json", "camera.eye"});
  expectRejected(render + " --set camera.projection=\"perspective\" --set camera.eye=[0,0,1e19]",
                 {"s.json", "camera.eye"});
  expectRejected(render + " --set camera.eye=[1e308,0,0] --set camera.target=[-1e308,0,0]",
                 {"s.json", "camera", "overflow"});
  expectRejected(render + " --set camera.up=[1e200,1e200,0]", {"s.json", "camera", "overflow"});
  EXPECT_FALSE(test::fs::exists(dir.file("o.png")));
  // Far, but within a million extents: traced (and the point-sized data is still there).
  std::string err;
  EXPECT_EQ(runFieldray(render + " --set camera.eye=[0,0,1e5] --set camera.height=2", &err), 0)
      << err;
}

TEST_F(Hostile, HugeVectorComponentsNormaliseInsteadOfVanishing) {
  // |[1e308, 0, 0]| overflows: the clip normal normalised to 0 and the plane was ignored.
  const std::string render = "render " + dir.file("s.json") + " -q -o " + dir.file("o.exr");
  auto peaks = [&](const std::string& sets) {
    EXPECT_EQ(runFieldray(render + sets), 0) << sets;
    ImageMetadata meta;
    return readPropertyImage(dir.file("o.exr"), meta).M;
  };
  const std::vector<float> whole = peaks("");
  const std::vector<float> huge =
      peaks(" --set clip='[{\"point\":[1.5,0,0],\"normal\":[1e308,0,0]}]'");
  const std::vector<float> unit = peaks(" --set clip='[{\"point\":[1.5,0,0],\"normal\":[1,0,0]}]'");
  EXPECT_EQ(huge, unit);   // the same plane
  EXPECT_NE(huge, whole);  // and it cuts
}

TEST_F(Hostile, RangesAndLatticesBeyondDoublePrecisionAreBadInput) {
  const std::string render = "render " + dir.file("s.json") + " -q -o " + dir.file("o.png");
  expectRejected(render + " --set field.range=[-1e308,1e308]", {"s.json", "field.range", "finite"});
  // A mixed spacing, an origin at 1e308: "internal: ArithmeticError: Inversion of singular
  // 3x3 matrix" (exit 1) before.
  expectRejected(render + " --set field.spacing=[1,1e300,1e-300]", {"c.raw", "field.spacing"});
  expectRejected(render + " --set field.origin=[1e308,0,0]", {"c.raw", "field.origin"});
  expectRejected(
      render + " --set fit=\"none\" --set field.origin=[1e17,0,0] --set field.spacing=1e15",
      {"c.raw", "fit"});
}

TEST_F(Hostile, InvalidUtf8InSetIsBadInput) {
  expectRejected("render " + dir.file("s.json") + " -o " + dir.file("o.png") +
                     " --set \"$(printf 'output=\\377.png')\"",
                 {"output", "UTF-8"});
  EXPECT_FALSE(test::fs::exists(dir.file("o.png")));
}

TEST_F(Hostile, FoldersAndEmptyNamesAsDataFiles) {
  test::fs::create_directories(dir.file("grid.vtk"));
  scene["field"] = {{"type", "vtk"}, {"file", "grid.vtk"}};
  write();
  expectRejected("render " + dir.file("s.json") + " -o " + dir.file("o.png"),
                 {"grid.vtk", "field.file", "directory"});
  test::writeText(dir.file("e.mhd"),
                  "NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT\nElementDataFile =\n");
  scene["field"] = {{"type", "mhd"}, {"file", "e.mhd"}};
  write();
  expectRejected("render " + dir.file("s.json") + " -o " + dir.file("o.png"),
                 {"e.mhd", "field.file", "ElementDataFile is empty"});
  // Found by fuzzing: a compressed MetaImage whose data file is a folder (or a name of NULs,
  // which became the folder) threw from the stream's first read: exit 1, an abort under a fuzzer.
  test::fs::create_directories(dir.file("sub"));
  for (const std::string& name : {std::string("sub"), std::string("\0\0x", 3)}) {
    test::writeText(dir.file("e.mhd"),
                    "NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT\n"
                    "CompressedData = True\nElementDataFile = " +
                        name + "\n");
    expectRejected("render " + dir.file("s.json") + " -o " + dir.file("o.png"),
                   {"e.mhd", "field.file", name == "sub" ? "is a directory" : "NUL byte"});
  }
}

TEST_F(Hostile, ExrAttributesClaimingMoreThanTheFileAreRefusedBeforeOpenExrAllocates) {
  // Found by fuzzing `color`: OpenEXR allocates an attribute by its claimed size, so a small
  // file whose string claims 1.9 GB took 2.3 GB. Patched here into a real property image.
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.exr")), 0);
  std::string bytes = test::readText(dir.file("p.exr"));
  const std::string key = std::string("fieldray:model") + '\0' + "string" + '\0';
  const auto at = bytes.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::int32_t huge = 1929379881;
  std::memcpy(&bytes[at + key.size()], &huge, 4);
  test::writeText(dir.file("big.exr"), bytes);
  expectRejected("color " + dir.file("big.exr") + " -o " + dir.file("c.png"),
                 {"big.exr", "fieldray:model", "claims 1929379881 bytes"});
  // A data window beyond the pixel limit.
  bytes = test::readText(dir.file("p.exr"));
  const std::string window = std::string("dataWindow") + '\0' + "box2i" + '\0';
  const auto w = bytes.find(window);
  ASSERT_NE(w, std::string::npos);
  const std::int32_t far = 1 << 30;
  std::memcpy(&bytes[w + window.size() + 4 + 12], &far, 4);  // yMax
  test::writeText(dir.file("tall.exr"), bytes);
  expectRejected("color " + dir.file("tall.exr") + " -o " + dir.file("c.png"),
                 {"tall.exr", "data window"});
  // A channel whose sampling OpenEXR would size its buffers by (a garbled list took 1.8 GB).
  bytes = test::readText(dir.file("p.exr"));
  const std::string list = std::string("channels") + '\0' + "chlist" + '\0';
  const auto l = bytes.find(list);
  ASSERT_NE(l, std::string::npos);
  const std::size_t first = l + list.size() + 4;  // the first channel's name
  const std::size_t fields = bytes.find('\0', first) + 1;
  const std::int32_t sampling = 1 << 20;
  std::memcpy(&bytes[fields + 8], &sampling, 4);
  test::writeText(dir.file("sampled.exr"), bytes);
  expectRejected("color " + dir.file("sampled.exr") + " -o " + dir.file("c.png"),
                 {"sampled.exr", "sampling"});
  // Deep data (the version's bit 0x800): OpenEXR would flatten it with sample counts from the
  // file. And a data window of another size than a box2i's, which OpenEXR reads as one anyway.
  bytes = test::readText(dir.file("p.exr"));
  bytes[5] = char(bytes[5] | 0x08);
  test::writeText(dir.file("deep.exr"), bytes);
  expectRejected("color " + dir.file("deep.exr") + " -o " + dir.file("c.png"),
                 {"deep.exr", "deep data"});
  bytes = test::readText(dir.file("p.exr"));
  const std::int32_t eight = 8;
  std::memcpy(&bytes[w + window.size()], &eight, 4);
  test::writeText(dir.file("short-window.exr"), bytes);
  expectRejected("color " + dir.file("short-window.exr") + " -o " + dir.file("c.png"),
                 {"short-window.exr", "dataWindow"});
}

TEST_F(Hostile, AWideShortExrIsReadWithoutAScanlineChunkBuffer) {
  // Found by fuzzing `color`: asked for float pixels, OpenImageIO converted through a buffer of
  // at least 256 scanlines whatever the image's height, 4 GiB for a 2-line image 524290 pixels
  // wide with 8 float channels. Read natively it needs the image (33 MB) and its copies, so it
  // reads under an address-space limit of 4 GiB that the old buffer alone exceeded.
#ifdef FIELDRAY_TEST_ASAN
  GTEST_SKIP() << "ulimit -v does not bound a process under AddressSanitizer";
#endif
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.exr")), 0);
  CodecImage image;
  std::vector<float> pixels;
  ASSERT_EQ(imageCodec().read(dir.file("p.exr"), 1 << 20, image, pixels), "");
  ASSERT_EQ(image.channels, 8);
  image.width = 524290;
  image.height = 2;
  image.compression = "zip";
  pixels.assign(std::size_t(image.width) * image.height * image.channels, 0.25f);
  ASSERT_EQ(
      imageCodec().writeVerified(dir.file("wide.exr"), dir.file("wide.exr"), image, pixels.data()),
      "");
  const std::string out = dir.file("info.txt");
  // One malloc arena: glibc reserves 64 MiB of address space per arena, up to 8 per core.
  const std::string cmd = "ulimit -v 4194304; MALLOC_ARENA_MAX=1 " + std::string(FIELDRAY_BINARY) +
                          " info " + dir.file("wide.exr") + " >" + out + " 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string said = test::readText(out);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << said;
  EXPECT_NE(said.find("524290 x 2"), std::string::npos) << said;
  EXPECT_NE(said.find("channel I         0.25 0.25"), std::string::npos) << said;
}

TEST_F(Hostile, ColorRefusesItsInputByAnotherName) {
  ASSERT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("p.exr")), 0);
  test::fs::create_symlink(dir.file("p.exr"), dir.file("link.exr"));
  expectRejected("color " + dir.file("p.exr") + " -o " + dir.file("link.exr"), {"overwrite"});
  expectRejected("color " + dir.file("p.exr") + " -o " + dir.file("./p.exr"), {"overwrite"});
}

TEST_F(Hostile, ASignalDuringTheWriteLeavesNoStagedFile) {
  // A large EXR takes long enough to write that a signal can arrive while the stage file
  // ".big.exr.tmpPID" exists: the process waits for it to appear, then signals the renderer.
  // Both signals are delivered (job control on, so the shell does not ignore SIGINT).
  for (const char* signal : {"TERM", "INT"}) {
    const std::string script =
        "set -m; " + std::string(FIELDRAY_BINARY) + " render " + dir.file("s.json") +
        " -q --size 2000x2000 -o " + dir.file("big.exr") + " & pid=$!; " +
        "for i in $(seq 4000); do ls -a " + dir.file("") +
        " | grep -q '^\\.big\\.exr\\.tmp' && break; sleep 0.002; done; kill -" + signal +
        " $pid; wait $pid; echo $? > " + dir.file("rc");
    test::writeText(dir.file("signal.sh"), script);
    ASSERT_EQ(std::system(("bash " + dir.file("signal.sh")).c_str()), 0);
    std::ifstream rc(dir.file("rc"));
    int status = 0;
    rc >> status;
    std::vector<std::string> left;
    for (const auto& entry : test::fs::directory_iterator(dir.file("")))
      if (entry.path().filename().string().rfind(".big.exr.tmp", 0) == 0)
        left.push_back(entry.path().filename().string());
    EXPECT_TRUE(left.empty()) << signal << ": " << left.front();
    // Killed by the signal (128 + n) or, when it arrived after the rename, finished (0).
    EXPECT_TRUE(status == 0 || status > 128) << status;
    test::fs::remove(dir.file("big.exr"));
  }
}

TEST_F(Hostile, ClaimsBeyondTheMemoryBudgetNameTheSizeNeeded) {
  // 40³ float32 samples: 250 KiB, over a budget of 100 KiB; then a budget that is not a size.
  test::writeRawFloat(dir.file("c.raw"), 40, 40, 40, [](int i, int, int) { return 0.01 * i; });
  scene["field"]["dims"] = {40, 40, 40};
  write();
  ::setenv("FIELDRAY_MEMORY_LIMIT", "100K", 1);
  expectRejected(
      "render " + dir.file("s.json") + " -o " + dir.file("o.png"),
      {"c.raw", "field.dims", "needs 250.0 KiB", "budget of 100.0 KiB", "FIELDRAY_MEMORY_LIMIT"});
  ::setenv("FIELDRAY_MEMORY_LIMIT", "lots", 1);
  expectRejected("render " + dir.file("s.json") + " -o " + dir.file("o.png"),
                 {"FIELDRAY_MEMORY_LIMIT", "not a size"});
  ::setenv("FIELDRAY_MEMORY_LIMIT", "1M", 1);
  std::string err;
  EXPECT_EQ(runFieldray("render " + dir.file("s.json") + " -q -o " + dir.file("o.png"), &err), 0)
      << err;
  ::unsetenv("FIELDRAY_MEMORY_LIMIT");
}

TEST_F(Hostile, PlyFilesAssimpWouldHangOrOverrunOn) {
  // Found by fuzzing assimp, now fieldray's own reader's cases: a header without end_header
  // (assimp spun), a face index past the vertices (assimp's later steps read out of bounds), a
  // vertex count the file cannot hold (assimp spent minutes).
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "end_hdr\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "unknown header line \"end_hdr\""},
      {head + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99\n", "refers to vertex 99 of 3"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
       "end_header\n",
       "claims 1000000000 items"}};
  for (const auto& [body, mentions] : cases) {
    test::writeText(dir.file("m.ply"), body);
    expectRejected("info " + dir.file("m.ply"), {"m.ply", mentions});
  }
}

}  // namespace
}  // namespace fieldray
