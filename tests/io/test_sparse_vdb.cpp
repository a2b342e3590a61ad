// Sparse VDBs: the brick sampler against the dense lattice, the extent as the
// field's support, memory that follows the active voxels, truncated files refused.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <tuple>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/render.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using test::TempDir;

/// Blobs at negative and positive coordinates, one constant active tile (8³ voxels at a
/// leaf-aligned origin, stored as a tile) and a stray inactive voxel holding a non-background
/// value (which must read as the background).
openvdb::FloatGrid::Ptr blobGrid() {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
  auto acc = grid->getAccessor();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const openvdb::Coord centres[] = {{-13, 4, 2}, {10, -9, 6}, {3, 12, -11}};
  for (const auto& c : centres)
    for (int k = -6; k <= 6; ++k)
      for (int j = -6; j <= 6; ++j)
        for (int i = -6; i <= 6; ++i) {
          const double r2 = i * i + j * j + k * k;
          if (r2 > 36) continue;
          acc.setValue(c.offsetBy(i, j, k), float(std::exp(-r2 / 12) * (0.8 + 0.4 * u(rng))));
        }
  grid->tree().addTile(/*level*/ 1, openvdb::Coord(16, 16, 16), 0.6f, true);
  acc.setValueOff(openvdb::Coord(-30, -30, -30), 5.0f);
  return grid;
}

std::string writeGrid(const TempDir& dir, const std::string& name, openvdb::FloatGrid::Ptr grid) {
  const std::string path = dir.file(name);
  openvdb::io::File(path).write({grid});
  return path;
}

json vdbScene(const std::string& file) {
  return json{{"field", {{"type", "vdb"}, {"file", file}}},
              {"image", {{"width", 40}, {"height", 32}}},
              {"camera", {{"eye", {0.8, 0.6, 1.7}}, {"target", {0, 0, 0}}, {"fov", 50}}},
              {"model", {{"tau", 3}, {"gamma", 1.5}, {"step", 0.5}}}};
}

PropertyImage render(json s, const TempDir& dir) {
  return renderProperties(*buildScene(parseScene(s, dir.file("scene.json"))));
}

TEST(SparseVdb, BricksEqualTheDenseLattice) {
  TempDir dir;
  writeGrid(dir, "blobs.vdb", blobGrid());
  json s = vdbScene("blobs.vdb");
  for (bool lit : {false, true}) {
    if (lit) s["lights"] = {{{"direction", {0, 1, 1}}}};
    json dense = s;
    dense["field"]["storage"] = "dense";
    const PropertyImage a = render(s, dir), b = render(dense, dir);
    int hits = 0;
    for (std::size_t i = 0; i < a.pixelCount(); ++i) {
      EXPECT_NEAR(a.A[i], b.A[i], 1e-6 * (1 + b.A[i])) << i;
      EXPECT_NEAR(a.I[i], b.I[i], 1e-6 * (1 + b.I[i])) << i;
      EXPECT_NEAR(a.M[i], b.M[i], 1e-6) << i;
      EXPECT_NEAR(a.C[i], b.C[i], 1e-5) << i;
      hits += a.A[i] > 0.05;
    }
    EXPECT_GT(hits, 30);
  }
  // The loaded field is the sparse one, reading the grid's leaves in place.
  const auto scene = buildScene(parseScene(s, dir.file("scene.json")));
  const auto* sparse = std::get_if<SparseGridField>(&scene->data->field);
  ASSERT_TRUE(sparse);
  EXPECT_GT(sparse->samples.leafCount(), 8u);
}

TEST(SparseVdb, TheExtentIsTheSupportSoBackgroundVoxelsChangeNothing) {
  TempDir dir;
  auto grid = blobGrid();
  writeGrid(dir, "a.vdb", grid);
  // The same field with far-away voxels switched on that hold the background.
  auto more = grid->deepCopy();
  more->tree().setValueOn(openvdb::Coord(-40, 30, 25), 0.0f);
  more->tree().setValueOn(openvdb::Coord(35, -28, -33), 0.0f);
  writeGrid(dir, "b.vdb", more);
  // Orthographic rays along −z in world units, a 1-voxel step: samples fall on voxel centres
  // whichever extent the rays enter, and trilinear is linear between them along the ray.
  json s = vdbScene("a.vdb");
  s["fit"] = "none";
  s["camera"] = {{"projection", "orthographic"},
                 {"eye", {0.1, 0.3, 40}},
                 {"target", {0.1, 0.3, 0}},
                 {"height", 22.0}};
  s["model"]["step"] = 1;
  s["field"]["range"] = {0, 1};  // b's active values include 0: keep ρ the same
  json t = s;
  t["field"]["file"] = "b.vdb";
  for (const char* storage : {"sparse", "dense"}) {
    s["field"]["storage"] = t["field"]["storage"] = storage;
    const PropertyImage a = render(s, dir), b = render(t, dir);
    int hits = 0;
    for (std::size_t i = 0; i < a.pixelCount(); ++i) {
      EXPECT_NEAR(a.A[i], b.A[i], 1e-6) << storage << " " << i;
      EXPECT_NEAR(a.M[i], b.M[i], 1e-6) << storage << " " << i;
      EXPECT_NEAR(a.C[i], b.C[i], 1e-4) << storage << " " << i;
      hits += a.A[i] > 0.05;
    }
    EXPECT_GT(hits, 50) << storage;
  }
  // A blob whose active voxels end at the box edge keeps its rim: the extent is one voxel
  // wider than the active box on every side.
  const auto scene = buildScene(parseScene(s, dir.file("scene.json")));
  const auto box = grid->evalActiveVoxelBoundingBox();
  const auto& dense = std::get<GridField>(scene->data->field);
  EXPECT_EQ(dense.extentMax.x(), box.dim().x() + 1);
}

/// `count` blobs of 4³ active voxels, each inside its own leaf, at distinct random leaves of a
/// box `side` voxels wide.
openvdb::FloatGrid::Ptr scatteredBlobs(int count, int side) {
  auto grid = openvdb::FloatGrid::create(0.0f);
  auto acc = grid->getAccessor();
  std::mt19937 rng(11);
  const int leaves = side / 8;
  std::uniform_int_distribution<int> pick(0, leaves - 1);
  std::set<std::tuple<int, int, int>> used;
  while (int(used.size()) < count) {
    const auto slot = std::make_tuple(pick(rng), pick(rng), pick(rng));
    if (!used.insert(slot).second) continue;
    const openvdb::Coord o(8 * std::get<0>(slot) + 2, 8 * std::get<1>(slot) + 2,
                           8 * std::get<2>(slot) + 2);
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) acc.setValue(o.offsetBy(i, j, k), 1.0f);
  }
  return grid;
}

TEST(SparseVdb, MemoryFollowsTheActiveVoxelsNotTheBox) {
  TempDir dir;
  openvdb::initialize();
  auto held = [&](int count, int side, double& sparsity) {
    const auto grid = scatteredBlobs(count, side);
    writeGrid(dir, "blobs.vdb", grid);
    FieldDesc desc;
    desc.file = dir.file("blobs.vdb");
    const SparseGridField f = loadSparseVdbField(desc);
    sparsity = double(grid->evalActiveVoxelBoundingBox().volume()) / grid->activeVoxelCount();
    EXPECT_EQ(f.samples.leafCount(), std::size_t(count));
    return double(f.samples.bytes());
  };
  double s0, s1, s2;
  const double small = held(300, 512, s0), large = held(300, 2048, s1), more = held(1200, 2048, s2);
  EXPECT_GT(s0, 100);  // over 100× sparser than its box
  EXPECT_GT(s1 / s0, 50);
  // The tree's nodes, not the box: a box 64× larger holding the same voxels costs under 8×
  // (more of its 128³ nodes are occupied), 4× the voxels in one box at most 4×, and the large
  // box under 1/1000 of its dense lattice.
  EXPECT_LT(large / small, 8);
  EXPECT_LT(more / large, 4.2);
  EXPECT_LT(large, 1e-3 * 4 * std::pow(2049.0, 3));
}

TEST(SparseVdb, FieldValueAbsTakesTheMagnitudeOfActiveValuesAndTheBackground) {
  TempDir dir;
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(-0.25f);
  grid->setName("velocity_x");
  grid->tree().setValue(openvdb::Coord(0, 0, 0), -2.0f);
  grid->tree().setValue(openvdb::Coord(9, 3, 1), 1.0f);
  grid->tree().setValue(openvdb::Coord(4, 4, 4), -std::numeric_limits<float>::infinity());
  FieldDesc desc;
  desc.file = writeGrid(dir, "v.vdb", grid);
  desc.value = FieldDesc::Value::Abs;
  const SparseGridField sparse = loadSparseVdbField(desc);
  // −inf is the finite min (−2) before the magnitude: |−2| = 2.
  EXPECT_EQ(sparse.valueRange.lo, 1);
  EXPECT_EQ(sparse.valueRange.hi, 2);
  EXPECT_EQ(sparse.samples.background(), 0.25f);
  EXPECT_EQ(sparse.info.name, "|velocity_x|");
  EXPECT_EQ(sparse.info.nonFinite, 1u);
  const GridField dense = loadVdbField(desc);
  EXPECT_EQ(dense.valueRange.lo, 1);
  EXPECT_EQ(dense.info.name, "|velocity_x|");
  // Raw: the values as they are; auto: −2 … 1 is a signed amplitude, so its magnitude.
  desc.value = FieldDesc::Value::Raw;
  EXPECT_EQ(loadSparseVdbField(desc).valueRange.lo, -2);
  desc.value = FieldDesc::Value::Auto;
  EXPECT_EQ(loadSparseVdbField(desc).valueRange.lo, 1);
}

TEST(SparseVdb, TruncatedAndDamagedFilesExitTwo) {
  TempDir dir;
  const std::string whole = writeGrid(dir, "blobs.vdb", blobGrid());
  const auto size = std::filesystem::file_size(whole);
  std::string bytes(size, '\0');
  {
    std::ifstream in(whole, std::ios::binary);
    in.read(bytes.data(), std::streamsize(size));
  }
  test::writeText(dir.file("scene.json"), vdbScene("cut.vdb").dump());
  for (std::size_t keep : {size / 2, size - 1, std::size_t(300), std::size_t(12)}) {
    test::writeText(dir.file("cut.vdb"), bytes.substr(0, keep));
    for (const std::string& command :
         {"render " + dir.file("scene.json") + " -o " + dir.file("out.png"),
          "info " + dir.file("cut.vdb")}) {
      std::string err;
      EXPECT_EQ(test::runFieldray(command, &err), 2) << keep << " " << command << "\n" << err;
      EXPECT_NE(err.find("cut.vdb"), std::string::npos) << err;
      EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
    }
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.png")));
  }
  std::string err;
  EXPECT_EQ(test::runFieldray("info " + whole, &err), 0) << err;
}

// A field without "grid" reads "density" when the file has it (Houdini's and Blender's caches
// put empty grids such as color_b before it), else the first float grid with active voxels.
TEST(SparseVdb, WithoutAGridNameTheDensityOrTheFirstNonEmptyGridIsRead) {
  TempDir dir;
  auto empty = [](const std::string& name) {
    auto g = openvdb::FloatGrid::create(0.0f);
    g->setName(name);
    return g;
  };
  auto smoke = blobGrid();
  const std::string cache = dir.file("cache.vdb");
  openvdb::io::File(cache).write({empty("color_b"), empty("color_g"), smoke, empty("flame")});
  auto render = [&](const std::string& file, const std::string& grid) {
    json scene = vdbScene(file);
    if (!grid.empty()) scene["field"]["grid"] = grid;
    return renderProperties(*buildScene(parseScene(scene, dir.file("scene.json"))));
  };
  const PropertyImage named = render(cache, "density"), chosen = render(cache, "");
  EXPECT_EQ(named.A, chosen.A);
  EXPECT_GT(*std::max_element(chosen.A.begin(), chosen.A.end()), 0.1f);
  // No "density": the first grid with active voxels, not the empty ones before it.
  smoke->setName("smoke");
  const std::string other = dir.file("other.vdb");
  openvdb::io::File(other).write({empty("color_b"), smoke});
  EXPECT_EQ(render(other, "").A, named.A);
  // The quick look of the cache renders (it once failed on color_b's missing voxels).
  std::string err;
  EXPECT_EQ(test::runFieldray("render " + cache + " -q --size 32x24 -o " + dir.file("q.png"), &err),
            0)
      << err;
}

TEST(SparseVdb, AMantaflowCacheIsZUpAndInfoListsEveryGrid) {
  // Blender's fluid caches (Mantaflow) hold `flags` and `phi_*` grids beside the smoke, some of
  // them empty level sets or of other types: the world is z-up, and info lists every grid.
  TempDir dir;
  auto named = [](openvdb::GridBase::Ptr g, const std::string& name) {
    g->setName(name);
    return g;
  };
  auto emptyLevelSet = openvdb::FloatGrid::create(0.1f);
  emptyLevelSet->setGridClass(openvdb::GRID_LEVEL_SET);
  const std::string cache = dir.file("fluid_data_0001.vdb");
  openvdb::io::File(cache).write(
      {named(blobGrid(), "density"), named(openvdb::Int32Grid::create(0), "flags"),
       named(emptyLevelSet, "phi_obs"), named(openvdb::Vec3SGrid::create(), "velocity"),
       named(openvdb::FloatGrid::create(0), "temperature")});
  json scene = {{"field", {{"type", "vdb"}, {"file", cache}}},
                {"image", {{"width", 24}, {"height", 20}}}};
  const auto look = buildScene(parseScene(scene, dir.file("scene.json")));
  EXPECT_EQ(look->data->info.frame, WorldFrame::ZUp);
  EXPECT_EQ(look->data->info.name, "density");
  EXPECT_NEAR(look->view.camera.up.z(), 1, 1e-12);  // the framing camera keeps z up
  // Without the tell-tale grids the same smoke is y-up (OpenVDB's and Houdini's convention).
  auto smoke = blobGrid();
  smoke->setName("density");
  const std::string plain = writeGrid(dir, "plain.vdb", smoke);
  scene["field"]["file"] = plain;
  const auto yUp = buildScene(parseScene(scene, dir.file("scene.json")));
  EXPECT_EQ(yUp->data->info.frame, WorldFrame::Unknown);
  // info: every grid, the empty ones as empty, no ±2147483647 box, exit 0.
  const std::string text = test::infoOf(dir, cache);
  for (const char* line : {"grid \"density\"", "grid \"flags\"", "grid \"phi_obs\"",
                           "grid \"velocity\"", "grid \"temperature\"", "frame         z-up"})
    EXPECT_NE(text.find(line), std::string::npos) << line << " not in\n" << text;
  EXPECT_NE(text.find("active voxels 0 (empty)"), std::string::npos) << text;
  EXPECT_EQ(text.find("2147483647"), std::string::npos) << text;
}

// Nodes at the ends of the 32-bit index range, under a small recorded extent (fieldray:extent
// metadata its leaves do not keep, as an input of the VDB fuzzer had): refused with exit 2 in
// both storages and by info, where the walk's box and the dilation once overflowed (a
// sanitizer finding; the sanitizer pass runs this test too).
TEST(SparseVdb, NodesBeyondTheIndexRangeAreRefused) {
  TempDir dir;
  const int far = std::numeric_limits<int>::max() - 2, near = std::numeric_limits<int>::min() + 1;
  const int kEdge = (1 << 23) - 1;
  for (const openvdb::Coord& voxel :
       {openvdb::Coord(far, 0, 0), openvdb::Coord(0, near, 0), openvdb::Coord(3, 4, far)}) {
    auto grid = blobGrid();
    grid->tree().setValue(voxel, 0.5f);
    grid->insertMeta("fieldray:extent_min", openvdb::Vec3IMetadata(openvdb::Vec3i(-20, -20, -20)));
    grid->insertMeta("fieldray:extent_max", openvdb::Vec3IMetadata(openvdb::Vec3i(20, 20, 20)));
    const std::string file = writeGrid(dir, "far.vdb", grid);
    for (const std::string storage : {"sparse", "dense"}) {
      json scene = vdbScene(file);
      scene["field"]["storage"] = storage;
      test::writeText(dir.file("scene.json"), scene.dump());
      std::string err;
      const int rc = test::runFieldray(
          "render " + dir.file("scene.json") + " -o " + dir.file("far.png"), &err);
      EXPECT_EQ(rc, 2) << storage << " " << voxel << ": " << err;
      EXPECT_NE(err.find("far.vdb: field.grid: grid \"density\" has nodes beyond index "
                         "coordinate ±8388608"),
                std::string::npos)
          << err;
    }
    std::string err;
    EXPECT_EQ(test::runFieldray("info " + file, &err), 2) << err;
  }
  // A recorded extent beyond the range is refused too; a grid just inside it is read.
  auto grid = blobGrid();
  grid->insertMeta("fieldray:extent_min", openvdb::Vec3IMetadata(openvdb::Vec3i(-20, -20, far)));
  grid->insertMeta("fieldray:extent_max", openvdb::Vec3IMetadata(openvdb::Vec3i(20, 20, far)));
  test::writeText(dir.file("scene.json"), vdbScene(writeGrid(dir, "far.vdb", grid)).dump());
  std::string err;
  EXPECT_EQ(
      test::runFieldray("render " + dir.file("scene.json") + " -o " + dir.file("far.png"), &err),
      2);
  EXPECT_NE(err.find("fieldray:extent metadata beyond index coordinate"), std::string::npos) << err;
  // The last voxels the sparse sampler reaches: the extent, grown by a voxel, must end below
  // 2^23, where its leaf keys end.
  for (const int x : {kEdge - 1, kEdge}) {
    grid = blobGrid();
    grid->tree().setValue(openvdb::Coord(x, 0, 0), 0.5f);
    test::writeText(dir.file("scene.json"), vdbScene(writeGrid(dir, "edge.vdb", grid)).dump());
    EXPECT_EQ(
        test::runFieldray("render " + dir.file("scene.json") + " -o " + dir.file("edge.png"), &err),
        x == kEdge ? 2 : 0)
        << x << ": " << err;
  }
}

}  // namespace
}  // namespace fieldray
