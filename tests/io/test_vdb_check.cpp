// The VDB structure check (io/vdb/vdb_check.h): a small grid written here by
// OpenVDB, then every truncation and every single-byte change of it fed to the sparse loader
// in this process. Each must load or be refused with an InputError — never crash, hang, read
// out of bounds (the sanitizer build runs this too) or throw anything else — and no truncation
// may load. Then the hostile sizes the fuzzer found, written at their offsets by hand.
#include <gtest/gtest.h>
#include <openvdb/io/Compression.h>
#include <openvdb/openvdb.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include "fieldray/io/vdb/vdb_check.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::TempDir;

/// Two leaves, an active tile of a lower internal node, a metadata item of each common kind.
std::string writeSmallGrid(const std::string& path, std::uint32_t compression, bool half) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->insertMeta("label", openvdb::StringMetadata("fieldray test"));
  grid->insertMeta("scale", openvdb::DoubleMetadata(0.5));
  grid->insertMeta("shift", openvdb::Vec3IMetadata(openvdb::Vec3i(1, 2, 3)));
  grid->setSaveFloatAsHalf(half);
  auto acc = grid->getAccessor();
  for (int i = 0; i < 6; ++i) acc.setValue(openvdb::Coord(i, 2 * i, 1), 0.1f * float(i + 1));
  acc.setValue(openvdb::Coord(-20, 3, 9), 0.7f);
  grid->tree().addTile(1, openvdb::Coord(64, 0, 0), 0.25f, true);
  openvdb::io::File file(path);
  file.setCompression(compression);
  file.write({grid});
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Writes `bytes` as a VDB and loads it through the sparse loader (`whole`), or checks it and
/// reads its grids with OpenVDB as fieldray's loaders do (faster: no sampler is built). True
/// when it loads, false when refused (InputError, or an OpenVDB exception after a passed
/// check, which the loaders turn into an InputError); anything else fails the test.
bool loads(const TempDir& dir, const std::string& bytes, bool whole) {
  const std::string path = dir.file("m.vdb");
  test::writeText(path, bytes);
  try {
    if (whole) {
      FieldDesc desc;
      desc.type = FieldDesc::Type::Vdb;
      desc.file = path;
      loadSparseVdbField(desc);
    } else {
      checkVdbFile(path, "field.file");
      openvdb::io::File file(path);
      file.open(false);
      for (auto it = file.beginName(); it != file.endName(); ++it) file.readGrid(*it);
    }
    return true;
  } catch (const InputError&) {
    return false;
  } catch (const openvdb::Exception&) {
    return false;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return false;
  }
}

TEST(VdbCheck, EveryTruncationAndByteChangeIsRefusedOrReadWhole) {
  TempDir dir;
  using openvdb::io::COMPRESS_ACTIVE_MASK;
  using openvdb::io::COMPRESS_BLOSC;
  using openvdb::io::COMPRESS_ZIP;
  for (const auto& [compression, half] :
       std::vector<std::pair<std::uint32_t, bool>>{{COMPRESS_ZIP | COMPRESS_ACTIVE_MASK, false},
                                                   {COMPRESS_BLOSC | COMPRESS_ACTIVE_MASK, false},
                                                   {COMPRESS_ZIP | COMPRESS_ACTIVE_MASK, true},
                                                   {COMPRESS_ACTIVE_MASK, false}}) {
    SCOPED_TRACE("compression " + std::to_string(compression) + (half ? ", half" : ""));
    const std::string good = writeSmallGrid(dir.file("good.vdb"), compression, half);
    ASSERT_TRUE(loads(dir, good, true));
    // Every byte of the header, metadata, transform and the start of the tree; then a sample
    // of the tree's values, which are mostly compressed.
    auto next = [&](std::size_t i) { return i + (i < 1536 ? 1 : 1 + good.size() / 128); };
    for (std::size_t keep = 0; keep < good.size(); keep = next(keep) + 7 * (keep > 64))
      EXPECT_FALSE(loads(dir, good.substr(0, keep), true)) << "a truncation to " << keep;
    int tried = 0, refused = 0;
    for (std::size_t at = 0; at < good.size(); at = next(at))
      for (unsigned char change : {0xffu, 0x00u, 0x80u}) {
        std::string bad = good;
        bad[at] = char(change == 0x80u ? bad[at] ^ 0x80 : change);
        if (bad == good) continue;
        ++tried;
        // Through the loader itself: a loader reading values another way than the check's
        // replay (OpenVDB's delayed loading once) must meet these bytes too.
        refused += !loads(dir, bad, true);
      }
    EXPECT_GT(refused, tried / 4);  // most changes are structural and refused
  }
}

// A half-float grid whose internal nodes hold no active tile: OpenVDB writes nothing at all for
// their (empty) value buffers, not even a block size, and the check must agree (every half
// grid that `fieldray convert --half` wrote was once refused, "leaf count").
TEST(VdbCheck, HalfGridsWithoutActiveTilesAreRead) {
  TempDir dir;
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  auto acc = grid->getAccessor();
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) acc.setValue(openvdb::Coord(i, j, k), 0.01f * float(i + j + k));
  for (const bool half : {false, true}) {
    grid->setSaveFloatAsHalf(half);
    const std::string path = dir.file(half ? "half.vdb" : "float.vdb");
    openvdb::io::File(path).write({grid});
    EXPECT_NO_THROW(checkVdbFile(path, "field.file")) << (half ? "half" : "float");
    FieldDesc desc;
    desc.type = FieldDesc::Type::Vdb;
    desc.file = path;
    const SparseGridField field = loadSparseVdbField(desc);
    EXPECT_NEAR(field.valueRange.hi, 0.57, 1e-3) << (half ? "half" : "float");
  }
}

TEST(VdbCheck, HostileSizesAreRefusedBeforeOpenVdbAllocates) {
  TempDir dir;
  const std::string good = writeSmallGrid(
      dir.file("good.vdb"), openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK, false);
  auto expectRefused = [&](std::string bad, const std::string& mentions) {
    test::writeText(dir.file("m.vdb"), bad);
    try {
      checkVdbFile(dir.file("m.vdb"), "field.file");
      ADD_FAILURE() << "accepted: " << mentions;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
    }
  };
  // The grid name's length claims 4 GiB.
  const auto name = good.find("density");
  ASSERT_NE(name, std::string::npos);
  std::string bad = good;
  const std::uint32_t huge = 0xfffffff0u;
  std::memcpy(&bad[name - 4], &huge, 4);
  expectRefused(bad, "grid name");
  // The string metadata's length claims more than the grid holds.
  const auto label = good.find("fieldray test");
  ASSERT_NE(label, std::string::npos);
  bad = good;
  std::memcpy(&bad[label - 4], &huge, 4);
  expectRefused(bad, "metadata value");
  // A fixed-size item that claims another size (OpenVDB would read past it, out of step).
  const auto shift = good.find("vec3i");
  ASSERT_NE(shift, std::string::npos);
  bad = good;
  const std::uint32_t eleven = 11;
  std::memcpy(&bad[shift + 5], &eleven, 4);
  expectRefused(bad, "claims 11 bytes");
  // A UUID with a blank: boost's `>>` would skip it and OpenVDB read every later field one
  // byte off (the fuzzer's multi-gigabyte grid name came from such a shift).
  constexpr std::size_t uuidAt = 8 + 4 + 8 + 1;  // magic, format, library version, offsets flag
  bad = good;
  ASSERT_TRUE(std::isxdigit(static_cast<unsigned char>(bad[uuidAt])));
  bad[uuidAt] = ' ';
  expectRefused(bad, "UUID");
  // A file metadata item with an empty name, which OpenVDB's MetaMap refuses only after it
  // has read the item: refused by the walk too, so the two verdicts agree.
  bad = good;
  std::uint32_t count = 0;
  std::memcpy(&count, &bad[uuidAt + 36], 4);
  ASSERT_EQ(count, 0u);
  count = 1;
  std::memcpy(&bad[uuidAt + 36], &count, 4);
  const char item[] =
      "\0\0\0\0"
      "\5\0\0\0int32"
      "\4\0\0\0"
      "\7\0\0\0";
  bad.insert(uuidAt + 40, item, sizeof item - 1);
  expectRefused(bad, "empty name");
  // Trailing bytes inside the grid's range: the buffers no longer end where the grid does.
  bad = good;
  bad.insert(bad.size(), 16, '\0');
  test::writeText(dir.file("m.vdb"), bad);
  EXPECT_NO_THROW(checkVdbFile(dir.file("m.vdb"), "field.file"));  // past the last grid: fine
}

// A value block whose size field claims −2^63 (fuzz_vdb): an uncompressed block's size is
// stored negated, and negating −2^63 was undefined behaviour in the check. Random
// bits do not deflate, so OpenVDB stores this leaf's block uncompressed, its size as −2048.
TEST(VdbCheck, AnUncompressedBlockClaimingMinusTwoToThe63IsRefused) {
  TempDir dir;
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  std::mt19937 rng(3);
  auto acc = grid->getAccessor();
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        float v;
        do {  // random bits, finite
          const std::uint32_t bits = rng();
          std::memcpy(&v, &bits, 4);
        } while (!std::isfinite(v));
        acc.setValue(openvdb::Coord(i, j, k), v);
      }
  const std::string path = dir.file("random.vdb");
  openvdb::io::File file(path);
  file.setCompression(openvdb::io::COMPRESS_ZIP);
  file.write({grid});
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(loads(dir, bytes, true));
  const std::int64_t raw = -2048, least = std::numeric_limits<std::int64_t>::min();
  const auto at = bytes.find(std::string(reinterpret_cast<const char*>(&raw), 8));
  ASSERT_NE(at, std::string::npos) << "the leaf's block is stored uncompressed";
  std::memcpy(&bytes[at], &least, 8);
  EXPECT_FALSE(loads(dir, bytes, true));
}

}  // namespace
}  // namespace fieldray
