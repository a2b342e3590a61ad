// The VDB loader decodes a grid's leaves in parallel with OpenVDB's own per-leaf readers
// (docs/design.md §2). The truth here is OpenVDB's serial read of the same file
// (io::File::readGrid, whole or clipped): every voxel of every leaf, the leaf set, and the
// topology a split reads must be the same bits, for every compression and for half floats.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetUtil.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "fieldray/io/volume/field_loaders.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::TempDir;
using Origin = std::tuple<int, int, int>;

/// Blobs in four root children (beyond ±4096 on each axis), a constant active tile of a lower
/// node (8³ voxels) and one of an upper node (128³), and inactive voxels holding values other
/// than the background.
openvdb::FloatGrid::Ptr spreadGrid() {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.25f);
  grid->setName("density");
  grid->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
  auto acc = grid->getAccessor();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  const openvdb::Coord centres[] = {{-5000, 12, 7}, {4100, -4200, 9}, {3, 5000, -6000}, {0, 0, 0}};
  for (const auto& c : centres)
    for (int k = -9; k <= 9; ++k)
      for (int j = -9; j <= 9; ++j)
        for (int i = -9; i <= 9; ++i)
          if (i * i + j * j + k * k <= 81) acc.setValue(c.offsetBy(i, j, k), u(rng));
  for (int n = 0; n < 50; ++n) acc.setValueOff(openvdb::Coord(n, -n, 2 * n), 7.0f + n);
  grid->tree().addTile(1, openvdb::Coord(64, 64, 64), 0.5f, true);
  grid->tree().addTile(2, openvdb::Coord(-256, 256, 128), 0.75f, true);
  return grid;
}

std::string writeWith(const TempDir& dir, const openvdb::FloatGrid::Ptr& grid,
                      std::uint32_t compression, bool half) {
  const std::string path =
      dir.file("c" + std::to_string(compression) + (half ? "h" : "f") + ".vdb");
  grid->setSaveFloatAsHalf(half);
  openvdb::io::File file(path);
  file.setCompression(compression);
  file.write({grid});
  return path;
}

/// OpenVDB's serial read, made ready as the loader makes a grid (inactive voxels and tiles
/// the background, active tiles as leaves), clipped to a world box when one is given.
openvdb::FloatGrid::Ptr readSerially(const std::string& path,
                                     const openvdb::BBoxd* clip = nullptr) {
  openvdb::io::File file(path);
  file.open(false);
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(clip ? file.readGrid("density", *clip)
                                                            : file.readGrid("density"));
  file.close();
  grid->tree().voxelizeActiveTiles();
  return grid;
}

/// Every voxel of every leaf of `truth` as the loaded field samples it, and the leaf sets.
void expectSameLeaves(const openvdb::FloatGrid& truth, const SparseGridField& field,
                      const std::string& what, std::size_t minLeaves) {
  std::set<Origin> loaded;
  field.samples.forEachLeafOrigin([&](int i, int j, int k) { loaded.insert({i, j, k}); });
  std::set<Origin> expected;
  LeafSamples::Cache cache;
  std::size_t differing = 0;
  const float background = truth.background();
  for (auto leaf = truth.tree().cbeginLeaf(); leaf; ++leaf) {
    expected.insert({leaf->origin().x(), leaf->origin().y(), leaf->origin().z()});
    for (openvdb::Index n = 0; n < leaf->SIZE; ++n) {
      const openvdb::Coord c = leaf->offsetToGlobalCoord(n);
      const double want = leaf->isValueOn(n) ? double(leaf->getValue(n)) : double(background);
      differing += field.samples.sample(Vec3d(c.x(), c.y(), c.z()), cache) != want;
    }
  }
  EXPECT_EQ(differing, 0u) << what;
  EXPECT_EQ(loaded, expected) << what;
  EXPECT_GE(expected.size(), minLeaves) << what;
}

TEST(VdbGridRead, EveryLeafReadsAsOpenVdbsSerialReadForEveryCompression) {
  TempDir dir;
  const auto grid = spreadGrid();
  using openvdb::io::COMPRESS_ACTIVE_MASK;
  using openvdb::io::COMPRESS_BLOSC, openvdb::io::COMPRESS_NONE, openvdb::io::COMPRESS_ZIP;
  const std::uint32_t compressions[] = {COMPRESS_NONE, COMPRESS_ACTIVE_MASK,
                                        COMPRESS_ZIP | COMPRESS_ACTIVE_MASK,
                                        COMPRESS_BLOSC | COMPRESS_ACTIVE_MASK, COMPRESS_BLOSC};
  for (std::uint32_t compression : compressions)
    for (bool half : {false, true}) {
      const std::string path = writeWith(dir, grid, compression, half);
      FieldDesc desc;
      desc.file = path;
      // The upper node's tile is 4096 leaves.
      expectSameLeaves(*readSerially(path), loadSparseVdbField(desc), path, 4096 + 50);
    }
}

TEST(VdbGridRead, AClippedReadIsOpenVdbsClippedRead) {
  TempDir dir;
  const std::string path = writeWith(
      dir, spreadGrid(), openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK, false);
  // World boxes (voxels of 0.5) cutting through a blob, through both tiles, and missing all.
  const openvdb::BBoxd boxes[] = {{{-2600, -10, -10}, {-2497.3, 20, 20}},
                                  {{-200, -200, -200}, {61.2, 200, 200}},
                                  {{5000, 5000, 5000}, {5001, 5001, 5001}}};
  for (const auto& box : boxes) {
    VdbClip clip;
    clip.worldMin = Vec3d(box.min().x(), box.min().y(), box.min().z());
    clip.worldMax = Vec3d(box.max().x(), box.max().y(), box.max().z());
    clip.extentMin = Vec3d(-6000, -6000, -6000);
    clip.extentMax = Vec3d(6000, 6000, 6000);
    FieldDesc desc;
    desc.file = path;
    std::ostringstream what;
    what << box;
    expectSameLeaves(*readSerially(path, &box), loadSparseVdbField(desc, &clip), what.str(), 0);
  }
}

TEST(VdbGridRead, TheTopologyASplitReadsIsOpenVdbs) {
  TempDir dir;
  const std::string path = writeWith(dir, spreadGrid(), openvdb::io::COMPRESS_ZIP, true);
  FieldDesc desc;
  desc.file = path;
  const std::optional<VdbTopology> topology = readVdbTopology(desc);
  ASSERT_TRUE(topology);
  openvdb::io::File file(path);
  file.open(false);
  const auto truth = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("density"));
  double leafVoxels = 0, tileVoxels = 0;
  std::size_t leaves = 0;
  for (auto leaf = truth->tree().cbeginLeaf(); leaf; ++leaf, ++leaves)
    leafVoxels += double(leaf->onVoxelCount());
  auto tile = truth->tree().cbeginValueOn();
  tile.setMaxDepth(openvdb::FloatTree::ValueOnCIter::LEAF_DEPTH - 1);
  std::size_t tiles = 0;
  for (; tile; ++tile, ++tiles) tileVoxels += double(tile.getVoxelCount());
  ASSERT_EQ(tiles, 2u);
  ASSERT_EQ(topology->leafWeights.size(), leaves + tiles);
  double sum = 0;
  for (double w : topology->leafWeights) sum += w;
  EXPECT_EQ(sum, leafVoxels + tileVoxels);
  EXPECT_EQ(double(truth->activeVoxelCount()), leafVoxels + tileVoxels);
  // The first leaf's centre, in world units (voxels of 0.5).
  const openvdb::Coord first = truth->tree().cbeginLeaf()->origin();
  EXPECT_EQ(topology->leafCentres[0].x(), 0.5 * (first.x() + 3.5));
  EXPECT_EQ(topology->leafCentres[0].z(), 0.5 * (first.z() + 3.5));
}

TEST(VdbGridRead, AnInstancedGridReadsItsParentsTree) {
  TempDir dir;
  auto grid = spreadGrid();
  auto instance = grid->copyGrid();  // shares the tree: written as an instance
  instance->setName("copy");
  const std::string path = dir.file("instanced.vdb");
  openvdb::io::File(path).write({grid, instance});
  FieldDesc desc;
  desc.file = path;
  desc.grid = "copy";
  expectSameLeaves(*readSerially(writeWith(dir, grid, openvdb::io::COMPRESS_BLOSC, false)),
                   loadSparseVdbField(desc), "instance", 4096 + 50);
}

// The bundled VDBs (file format 222, written by OpenVDB 1.1 and by Houdini's exporter): the
// smoke's fog volume and the sphere's level set, made a fog volume by the loader and here.
TEST(VdbGridRead, TheSharedVdbsReadAsOpenVdbsSerialRead) {
  openvdb::initialize();
  for (const char* name : {"vdb/smoke.vdb", "vdb/sphere.vdb"}) {
    const std::string path = test::sharedData(name);
    if (path.empty()) GTEST_SKIP() << "../shared/data absent";
    openvdb::io::File file(path);
    file.open(false);
    const std::string grid = file.beginName().gridName();
    auto truth = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(grid));
    file.close();
    if (truth->getGridClass() == openvdb::GRID_LEVEL_SET) openvdb::tools::sdfToFogVolume(*truth);
    truth->tree().voxelizeActiveTiles();
    FieldDesc desc;
    desc.file = path;
    desc.grid = grid;
    expectSameLeaves(*truth, loadSparseVdbField(desc), name, 1000);
  }
}

/// A blosc block that the structure check passes (its sizes are right) and that does not
/// decode (its header names no compressor blosc has): exit 2 with one line naming the file,
/// in both storages, and nothing written. Each leaf is decoded on a TBB thread, so the
/// failure crosses threads; the sanitizer pass runs this test too.
TEST(VdbGridRead, ABlockThatDoesNotDecodeIsTheFilesError) {
  TempDir dir;
  const std::string good = writeWith(dir, spreadGrid(), openvdb::io::COMPRESS_BLOSC, false);
  std::string bytes(std::filesystem::file_size(good), '\0');
  std::ifstream(good, std::ios::binary).read(bytes.data(), std::streamsize(bytes.size()));
  // A leaf's blosc header: version 2, its codec's version, flags, 4-byte items, then 2048
  // bytes uncompressed (512 values: no active-mask compression), which no node's block has.
  const std::string header("\x02\x01", 2);
  std::size_t at = std::string::npos;
  for (std::size_t p = bytes.find(header); p != std::string::npos; p = bytes.find(header, p + 1))
    if (p + 16 <= bytes.size() && bytes[p + 3] == 4 &&
        bytes.compare(p + 4, 4, "\x00\x08\x00\x00", 4) == 0)
      at = p;
  ASSERT_NE(at, std::string::npos);
  bytes[at + 2] = char((std::uint8_t(bytes[at + 2]) & 0x1f) | (6 << 5));  // compressor 6: none
  const std::string bad = dir.file("bad.vdb");
  test::writeText(bad, bytes);
  for (const char* storage : {"sparse", "dense"}) {
    test::writeText(dir.file("scene.json"),
                    std::string(R"({"field": {"type": "vdb", "file": "bad.vdb", "storage": ")") +
                        storage + R"("}, "image": {"width": 16, "height": 16}})");
    std::string err;
    EXPECT_EQ(
        test::runFieldray("render " + dir.file("scene.json") + " -o " + dir.file("o.png"), &err), 2)
        << storage << err;
    EXPECT_NE(err.find("bad.vdb"), std::string::npos) << err;
    EXPECT_NE(err.find("field.file"), std::string::npos) << err;
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("o.png")));
  }
}

}  // namespace
}  // namespace fieldray
