// `fieldray convert`: ranges, normalisation, resampling, level sets, and converted grids that
// render like their sources.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <zlib.h>

#include <cmath>
#include <iterator>

#include "fieldray/io/image/image_io.h"
#include "fieldray/io/volume/field_loaders.h"
#include "segy_util.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::TempDir;

openvdb::FloatGrid::Ptr readDensity(const std::string& path) {
  openvdb::initialize();
  openvdb::io::File file(path);
  file.open();
  return openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("density"));
}

TEST(Convert, RangeNormalizeAndVoxelSize) {
  TempDir dir;
  const int n = 9;
  // v = 2 + x (x in voxels, spacing 0.5): normalised over --range 2,6 → (v − 2)/4.
  test::writeRawFloat(dir.file("v.raw"), n, n, n, [](int i, int, int) { return 2.0 + i; });
  const nlohmann::json js = {{"field",
                              {{"type", "raw"},
                               {"file", "v.raw"},
                               {"dims", {n, n, n}},
                               {"dtype", "float32"},
                               {"spacing", 0.5}}}};
  test::writeText(dir.file("v.json"), js.dump());
  std::string err;
  ASSERT_EQ(test::runFieldray("convert " + dir.file("v.json") + " " + dir.file("n.vdb") +
                                  " --range 2,6 --normalize",
                              &err),
            0)
      << err;
  auto grid = readDensity(dir.file("n.vdb"));
  auto acc = grid->getConstAccessor();
  for (int i = 0; i < n; ++i)
    EXPECT_FLOAT_EQ(acc.getValue(openvdb::Coord(i, 3, 4)), std::min(1.0f, float(i) / 4)) << i;
  EXPECT_EQ(grid->metaValue<openvdb::Vec2d>("fieldray:value_range"), openvdb::Vec2d(0, 1));
  // --range alone is recorded and becomes the default normalisation of the converted grid.
  ASSERT_EQ(test::runFieldray(
                "convert " + dir.file("v.json") + " " + dir.file("r.vdb") + " --range 0,20", &err),
            0)
      << err;
  grid = readDensity(dir.file("r.vdb"));
  EXPECT_FLOAT_EQ(grid->getConstAccessor().getValue(openvdb::Coord(5, 0, 0)), 7.0f);  // unchanged
  FieldDesc d;
  d.file = dir.file("r.vdb");
  const GridField f = loadVdbField(d);
  EXPECT_DOUBLE_EQ(f.valueRange.lo, 0);
  EXPECT_DOUBLE_EQ(f.valueRange.hi, 20);
  // --voxel-size 0.25 (half the spacing): trilinear resampling of a linear field is exact.
  ASSERT_EQ(
      test::runFieldray(
          "convert " + dir.file("v.json") + " " + dir.file("h.vdb") + " --voxel-size 0.25", &err),
      0)
      << err;
  grid = readDensity(dir.file("h.vdb"));
  EXPECT_EQ(grid->voxelSize(), openvdb::Vec3d(0.25, 0.25, 0.25));
  acc = grid->getConstAccessor();
  for (int i = 0; i <= 16; ++i)
    EXPECT_NEAR(acc.getValue(openvdb::Coord(i, 8, 8)), 2.0 + i * 0.25 / 0.5, 1e-5) << i;
  EXPECT_EQ(grid->metaValue<openvdb::Vec3i>("fieldray:extent_max"), openvdb::Vec3i(16, 16, 16));
  // Bad ranges are refused before anything is written.
  EXPECT_EQ(test::runFieldray(
                "convert " + dir.file("v.json") + " " + dir.file("bad.vdb") + " --range 5,1", &err),
            2);
  EXPECT_FALSE(test::fs::exists(dir.file("bad.vdb")));
}

TEST(Convert, MetaImageStreamsLikeRaw) {
  // An uncompressed .mha takes the streaming route; a compressed one the dense route; both
  // must store the same voxels.
  TempDir dir;
  const int nx = 10, ny = 7, nz = 12;
  test::writeRawFloat(dir.file("v.raw"), nx, ny, nz,
                      [](int i, int j, int k) { return (i + j) % 3 ? 0.0 : 1.0 + i - 0.5 * k; });
  std::ifstream in(dir.file("v.raw"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string header =
      "NDims = 3\nDimSize = 10 7 12\nElementSpacing = 0.5 0.5 2\nElementType = MET_FLOAT\n";
  test::writeText(dir.file("a.mha"), header + "ElementDataFile = LOCAL\n" + bytes);
  uLongf size = compressBound(uLong(bytes.size()));
  std::string z(size, '\0');
  compress(reinterpret_cast<Bytef*>(&z[0]), &size, reinterpret_cast<const Bytef*>(bytes.data()),
           uLong(bytes.size()));
  z.resize(size);
  test::writeText(dir.file("b.mha"),
                  header + "CompressedData = True\nElementDataFile = LOCAL\n" + z);
  std::string err;
  ASSERT_EQ(test::runFieldray("convert " + dir.file("a.mha") + " " + dir.file("a.vdb"), &err), 0)
      << err;
  ASSERT_EQ(test::runFieldray("convert " + dir.file("b.mha") + " " + dir.file("b.vdb"), &err), 0)
      << err;
  const auto a = readDensity(dir.file("a.vdb")), b = readDensity(dir.file("b.vdb"));
  EXPECT_EQ(a->activeVoxelCount(), b->activeVoxelCount());
  auto ea = a->getConstAccessor(), eb = b->getConstAccessor();
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const openvdb::Coord c(i, j, k);
        ASSERT_EQ(ea.getValue(c), eb.getValue(c));
        ASSERT_EQ(ea.isValueOn(c), eb.isValueOn(c));
      }
  EXPECT_EQ(a->voxelSize(), openvdb::Vec3d(0.5, 0.5, 2));
  EXPECT_EQ(a->metaValue<openvdb::Vec2d>("fieldray:value_range"),
            b->metaValue<openvdb::Vec2d>("fieldray:value_range"));
}

TEST(Convert, TheSpacingIsKeptOrGiven) {
  // A SEG-Y cube keeps its headers' bins (10 m, 20 m) and 4 ms samples; --spacing replaces
  // any input's (the streamed MetaImage's too); a mesh has none to replace.
  TempDir dir;
  test::writeSegy(
      dir.file("c.sgy"), 4, 3, 5, [](int xl, int il, int k) { return float(xl + il + k); },
      [](int il, int xl) {
        return test::TracePosition{1000 + 10 * xl, 5000 + 20 * il, 1};
      });
  std::string err;
  ASSERT_EQ(test::runFieldray("convert " + dir.file("c.sgy") + " " + dir.file("c.vdb"), &err), 0)
      << err;
  EXPECT_EQ(readDensity(dir.file("c.vdb"))->voxelSize(), openvdb::Vec3d(10, 20, 4));
  ASSERT_EQ(
      test::runFieldray(
          "convert " + dir.file("c.sgy") + " " + dir.file("s.vdb") + " --spacing 2,3,0.5", &err),
      0)
      << err;
  EXPECT_EQ(readDensity(dir.file("s.vdb"))->voxelSize(), openvdb::Vec3d(2, 3, 0.5));
  test::writeRawFloat(dir.file("v.raw"), 4, 4, 4, [](int i, int, int) { return 1.0 + i; });
  test::writeText(dir.file("a.mha"),
                  "NDims = 3\nDimSize = 4 4 4\nElementSpacing = 0.5 0.5 2\n"
                  "ElementType = MET_FLOAT\nElementDataFile = v.raw\n");
  ASSERT_EQ(
      test::runFieldray(
          "convert " + dir.file("a.mha") + " " + dir.file("m.vdb") + " --spacing 1,2,3", &err),
      0)
      << err;
  EXPECT_EQ(readDensity(dir.file("m.vdb"))->voxelSize(), openvdb::Vec3d(1, 2, 3));
  test::expectRejected(
      "convert " + dir.file("a.mha") + " " + dir.file("x.vdb") + " --spacing 1,0,3", {"--spacing"});
  // Voxels below what OpenVDB's transforms hold (it threw "nearly singular", exit 1) or beyond
  // what renders (1e300 was written, then refused by render): exit 2 before anything is written.
  test::expectRejected(
      "convert " + dir.file("a.mha") + " " + dir.file("x.vdb") + " --spacing 1e-10,1e-10,1e-10",
      {"a.mha", "--spacing", "OpenVDB"});
  test::expectRejected(
      "convert " + dir.file("a.mha") + " " + dir.file("x.vdb") + " --spacing 1e300,1,1",
      {"a.mha", "--spacing", "1e100"});
  EXPECT_FALSE(test::fs::exists(dir.file("x.vdb")));
  test::writeText(dir.file("t.vtk"),
                  "# vtk DataFile Version 3.0\nt\nASCII\n"
                  "DATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
                  "0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\n"
                  "CELL_TYPES 1\n10\nPOINT_DATA 4\nSCALARS f double 1\n"
                  "LOOKUP_TABLE default\n0 1 2 3\n");
  test::expectRejected("convert " + dir.file("t.vtk") + " " + dir.file("x.vdb") +
                           " --voxel-size 0.1 --spacing 1,1,1",
                       {"t.vtk", "--voxel-size"});
}

TEST(Convert, LevelSetsNeedFog) {
  const std::string sphere = test::sharedData("vdb/sphere.vdb");
  if (sphere.empty()) GTEST_SKIP() << "../shared/data is absent";
  TempDir dir;
  std::string err;
  EXPECT_EQ(test::runFieldray("convert " + sphere + " " + dir.file("s.vdb"), &err), 2);
  EXPECT_NE(err.find("--fog"), std::string::npos) << err;
  ASSERT_EQ(test::runFieldray("convert " + sphere + " " + dir.file("s.vdb") + " --fog", &err), 0)
      << err;
  const auto grid = readDensity(dir.file("s.vdb"));
  EXPECT_EQ(grid->getGridClass(), openvdb::GRID_FOG_VOLUME);
  float lo = 1e9f, hi = -1e9f;
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    lo = std::min(lo, *it);
    hi = std::max(hi, *it);
  }
  EXPECT_GE(lo, 0.0f);
  EXPECT_FLOAT_EQ(hi, 1.0f);
}

TEST(Convert, RawToVdbKeepsValuesAndRendersLikeItsSource) {
  TempDir dir;
  const int nx = 12, ny = 9, nz = 7;
  // Zero (inactive after conversion) around a blob, so the active box is smaller than the extent.
  auto f = [](int i, int j, int k) {
    return (i > 2 && i < 9 && j > 1 && k > 1) ? 1.0 + 0.1 * i - 0.05 * j * k : 0.0;
  };
  test::writeRawFloat(dir.file("v.raw"), nx, ny, nz, f);
  const nlohmann::json base = {{"field",
                                {{"type", "raw"},
                                 {"file", "v.raw"},
                                 {"dims", {nx, ny, nz}},
                                 {"dtype", "float32"},
                                 {"spacing", {0.5, 0.5, 1}}}},
                               {"image", {{"width", 24}, {"height", 20}}},
                               {"camera", {{"eye", {0.8, 0.6, 1.7}}, {"fov", 40}}},
                               {"model", {{"tau", 3}, {"gamma", 1.5}, {"step", 0.3}}}};
  test::writeText(dir.file("raw.json"), base.dump());
  std::string err;
  ASSERT_EQ(test::runFieldray("convert " + dir.file("raw.json") + " " + dir.file("v.vdb"), &err), 0)
      << err;

  openvdb::initialize();
  openvdb::io::File file(dir.file("v.vdb"));
  file.open();
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("density"));
  ASSERT_TRUE(grid);
  auto acc = grid->getConstAccessor();
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        ASSERT_EQ(acc.getValue(openvdb::Coord(i, j, k)), float(f(i, j, k))) << i << j << k;
  EXPECT_LT(grid->activeVoxelCount(), openvdb::Index64(nx * ny * nz));
  EXPECT_EQ(grid->voxelSize(), openvdb::Vec3d(0.5, 0.5, 1));

  nlohmann::json vdb = base;
  // The same normalisation for both, for a like-for-like comparison.
  vdb["field"] = {{"type", "vdb"}, {"file", "v.vdb"}, {"range", {0.0, 1.8}}};
  nlohmann::json raw = base;
  raw["field"]["range"] = {0.0, 1.8};
  test::writeText(dir.file("vdb.json"), vdb.dump());
  test::writeText(dir.file("raw.json"), raw.dump());
  ASSERT_EQ(test::runFieldray("render " + dir.file("raw.json") + " -q -o " + dir.file("a.exr")), 0);
  ASSERT_EQ(test::runFieldray("render " + dir.file("vdb.json") + " -q -o " + dir.file("b.exr")), 0);
  ImageMetadata m;
  const PropertyImage a = readPropertyImage(dir.file("a.exr"), m),
                      b = readPropertyImage(dir.file("b.exr"), m);
  int covered = 0;
  for (std::size_t i = 0; i < a.pixelCount(); ++i) {
    covered += a.A[i] > 0;
    EXPECT_NEAR(a.A[i], b.A[i], 1e-6) << i;
    EXPECT_NEAR(a.M[i], b.M[i], 1e-6) << i;
    EXPECT_NEAR(a.D[i], b.D[i], 1e-5) << i;
    EXPECT_NEAR(a.C[i], b.C[i], 1e-5) << i;
  }
  EXPECT_GT(covered, 50);
  // Never over the input; a bad output name leaves nothing.
  EXPECT_EQ(test::runFieldray("convert " + dir.file("v.vdb") + " " + dir.file("v.vdb"), &err), 2);
  EXPECT_EQ(test::runFieldray("convert " + dir.file("raw.json") + " " + dir.file("v.png"), &err),
            2);
}

// A scene with attributes converts to one VDB with a grid per attribute (raw values, named
// as the attribute), which renders with `{"grid": …}` attributes, sparse or dense, to the
// same a.peak and a.mean as the raw sources, and nothing is left beside the output.
TEST(Convert, AttributesBecomeGridsOfOneVdbThatRenderLikeTheirSources) {
  TempDir dir;
  const int n = 14;
  auto density = [](int i, int j, int k) {
    const double r2 = (i - 6.5) * (i - 6.5) + (j - 7.2) * (j - 7.2) + (k - 6.1) * (k - 6.1);
    return r2 < 30 ? std::exp(-r2 / 9) : 0.0;
  };
  auto temperature = [](int i, int j, int k) { return 300.0 + 40 * i + 7 * j - 3 * k; };
  test::writeRawFloat(dir.file("rho.raw"), n, n, n, density);
  test::writeRawFloat(dir.file("t.raw"), n, n, n, temperature);
  const nlohmann::json lattice = {{"type", "raw"}, {"dims", {n, n, n}}, {"dtype", "float32"}};
  nlohmann::json field = lattice;
  field["file"] = "rho.raw";
  field["attributes"]["T"] = lattice;
  field["attributes"]["T"]["file"] = "t.raw";
  const nlohmann::json view = {
      {"image", {{"width", 24}, {"height", 20}}}, {"camera", {{"view", "iso"}}}, {"fit", "none"}};
  nlohmann::json raw = view;
  raw["field"] = field;
  raw["field"]["range"] = {0, 1};
  test::writeText(dir.file("raw.json"), raw.dump());
  std::string err;
  ASSERT_EQ(test::runFieldray("convert " + dir.file("raw.json") + " " + dir.file("two.vdb"), &err),
            0)
      << err;
  EXPECT_EQ(
      std::distance(test::fs::directory_iterator(dir.file("")), test::fs::directory_iterator()), 4)
      << "rho.raw, t.raw, raw.json and two.vdb only";
  openvdb::initialize();
  openvdb::io::File file(dir.file("two.vdb"));
  file.open();
  auto t = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("T"));
  ASSERT_TRUE(t);
  EXPECT_EQ(t->getConstAccessor().getValue(openvdb::Coord(3, 4, 5)), float(temperature(3, 4, 5)));
  EXPECT_EQ(t->activeVoxelCount(), openvdb::Index64(n * n * n)) << "no tolerance for attributes";
  file.close();

  ASSERT_EQ(test::runFieldray("render " + dir.file("raw.json") + " -q -o " + dir.file("a.exr")), 0);
  ImageMetadata m;
  const PropertyImage a = readPropertyImage(dir.file("a.exr"), m);
  ASSERT_EQ(a.attributes.size(), 1u);
  for (const char* storage : {"sparse", "dense"}) {
    nlohmann::json vdb = view;
    vdb["field"] = {{"type", "vdb"},     {"file", "two.vdb"},
                    {"grid", "density"}, {"storage", storage},
                    {"range", {0, 1}},   {"attributes", {{"T", {{"grid", "T"}}}}}};
    test::writeText(dir.file("vdb.json"), vdb.dump());
    ASSERT_EQ(
        test::runFieldray("render " + dir.file("vdb.json") + " -q -o " + dir.file("b.exr"), &err),
        0)
        << err;
    const PropertyImage b = readPropertyImage(dir.file("b.exr"), m);
    ASSERT_EQ(b.attributes.size(), 1u);
    int covered = 0;
    for (std::size_t i = 0; i < a.pixelCount(); ++i) {
      covered += a.A[i] > 0;
      EXPECT_NEAR(a.attributes[0].peak[i], b.attributes[0].peak[i], 1e-3) << storage << " " << i;
      EXPECT_NEAR(a.attributes[0].mean[i], b.attributes[0].mean[i], 1e-2) << storage << " " << i;
    }
    EXPECT_GT(covered, 50);
  }
  // A grid the file does not have is refused naming the attribute's key.
  nlohmann::json missing = view;
  missing["field"] = {
      {"type", "vdb"}, {"file", "two.vdb"}, {"attributes", {{"T", {{"grid", "temperature"}}}}}};
  test::writeText(dir.file("missing.json"), missing.dump());
  test::expectRejected("render " + dir.file("missing.json") + " -q -o " + dir.file("c.exr"),
                       {"two.vdb", "field.attributes.T", "temperature"});
}

}  // namespace
}  // namespace fieldray
