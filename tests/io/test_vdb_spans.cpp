// The sparse path's hand-written parts against OpenVDB's own: the dilated leaf set read off
// the value masks (src/io/vdb/vdb_active_spans.cpp, compiled into this test) against
// OpenVDB's voxel-by-voxel dilation, the span walk (leaf steps clipped to each lower node's
// leaves) against OpenVDB's VolumeHDDA, and LeafSamples' trilinear reads across leaf faces,
// edges and corners against OpenVDB's BoxSampler.
#include <gtest/gtest.h>
#include <openvdb/math/DDA.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/Morphology.h>

#include <array>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "../../src/io/vdb/vdb_active_spans.h"
#include "fieldray/field/leaf_samples.h"

namespace fieldray {
namespace {

using Origins = std::set<std::tuple<int, int, int>>;

template <class TreeT>
Origins leafOrigins(const TreeT& tree) {
  Origins out;
  for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf)
    out.insert({leaf->origin().x(), leaf->origin().y(), leaf->origin().z()});
  return out;
}

/// Voxels scattered over a few leaves on both sides of 0 and of a 128³ node's boundary, most
/// of them on a leaf's faces, edges and corners (offset 0 or 7), where the dilation crosses.
openvdb::FloatGrid::Ptr boundaryVoxels(unsigned seed) {
  auto grid = openvdb::FloatGrid::create(0.0f);
  auto acc = grid->getAccessor();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> leaf(-3, 2), edge(0, 3), inner(1, 6);
  const auto offset = [&] {
    const int e = edge(rng);
    return e == 0 ? 0 : e == 1 ? 7 : inner(rng);
  };
  for (int n = 0; n < 60; ++n) {
    const openvdb::Coord origin(8 * leaf(rng) + (n % 2 ? 128 : 0), 8 * leaf(rng), 8 * leaf(rng));
    acc.setValue(origin.offsetBy(offset(), offset(), offset()), 0.25f + 0.01f * float(n));
  }
  return grid;
}

TEST(DilatedLeaves, AreTheLeavesOfOpenVdbsOneVoxelDilation) {
  openvdb::initialize();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto grid = boundaryVoxels(seed);
    openvdb::BoolTree expected;
    expected.topologyUnion(grid->tree());
    openvdb::tools::dilateActiveValues(expected, 1, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                       openvdb::tools::EXPAND_TILES);
    const Origins truth = leafOrigins(expected);
    EXPECT_EQ(leafOrigins(vdb::dilatedTopology(*grid)->tree()), truth) << seed;

    // The same leaves added to the grid itself, the new ones without a value buffer and the
    // grid's own leaves (and their values) untouched.
    const auto grown = grid->deepCopy();
    const std::size_t before = grown->tree().leafCount();
    EXPECT_EQ(vdb::addDilatedLeaves(grown->tree()), truth.size() - before) << seed;
    EXPECT_EQ(leafOrigins(grown->tree()), truth) << seed;
    auto original = grid->getConstAccessor();
    for (auto leaf = grown->tree().cbeginLeaf(); leaf; ++leaf) {
      if (original.probeConstLeaf(leaf->origin())) {
        EXPECT_FALSE(leaf->buffer().empty());
        EXPECT_EQ(leaf->getValueMask(), original.probeConstLeaf(leaf->origin())->getValueMask());
      } else {
        EXPECT_TRUE(leaf->buffer().empty()) << "an added leaf holds no values";
        EXPECT_TRUE(leaf->isEmpty()) << "and no active voxel";
      }
    }
  }
}

/// VolumeHDDA's spans of the ray, joined where they touch: what the walk replaced.
std::vector<RayInterval> volumeHddaSpans(const openvdb::FloatTree& tree, const Vec3d& o,
                                         const Vec3d& d, double t0, double t1) {
  using Ray = openvdb::math::Ray<double>;
  openvdb::math::VolumeHDDA<openvdb::FloatTree, Ray, 2> hdda;
  openvdb::tree::ValueAccessor<const openvdb::FloatTree, false> acc(tree);
  openvdb::CoordBBox box;
  for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) box.expand(leaf->getNodeBoundingBox());
  openvdb::CoordBBox tiles;
  tree.root().evalActiveBoundingBox(tiles, false);
  box.expand(tiles);
  box.max().offset(1);
  Ray ray(o, d, t0, t1);
  std::vector<RayInterval> out;
  if (!ray.clip(box)) return out;
  std::vector<Ray::TimeSpan> hits;
  hdda.hits(ray, acc, hits);
  for (const auto& span : hits) {
    const double a = std::max(span.t0, t0), b = std::min(span.t1, t1);
    if (b <= a) continue;
    if (!out.empty() && a <= out.back().t1)
      out.back().t1 = std::max(out.back().t1, b);
    else
      out.push_back({a, b});
  }
  return out;
}

// Blobs in several lower nodes of two root children, active tiles of a lower node (8³) and of
// an upper node (128³), and the dilation's partial leaves: every ray's spans are VolumeHDDA's
// to the clip's rounding, and walking leaves no partial leaf with a value buffer.
TEST(ActiveSpans, AreVolumeHddasWithLeafStepsClippedToEachNodesLeaves) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  auto acc = grid->getAccessor();
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> centre(-300, 300);
  std::vector<Vec3d> centres;
  for (int n = 0; n < 40; ++n) {
    const openvdb::Coord c(centre(rng) + (n % 3 ? 0 : 4100), centre(rng), centre(rng));
    centres.emplace_back(c.x(), c.y(), c.z());
    for (int k = -6; k <= 6; ++k)
      for (int j = -6; j <= 6; ++j)
        for (int i = -6; i <= 6; ++i)
          if (i * i + j * j + k * k <= 36) acc.setValue(c.offsetBy(i, j, k), 1.0f);
  }
  grid->tree().addTile(1, openvdb::Coord(16, 24, 40), 0.5f, true);
  grid->tree().addTile(2, openvdb::Coord(-512, 256, 0), 0.5f, true);
  grid->tree().voxelizeActiveTiles();  // as the sparse loader does, then the dilation
  grid->tree().addTile(2, openvdb::Coord(1024, -1024, 0), 0.5f, true);  // one kept as a tile
  centres.emplace_back(1100, -1000, 60);
  centres.emplace_back(-500, 300, 50);
  vdb::addDilatedLeaves(grid->tree());
  const auto spans = vdb::makeLeafActiveSpans(grid);
  ActiveSpans::Walker walker = spans->walker();
  // Rays from outside towards a point near a blob or a tile (within 20 voxels: most hit, some
  // graze or miss), a fiftieth of them along an axis (zero direction components).
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<std::size_t> pick(0, centres.size() - 1);
  struct Traced {
    Vec3d eye, dir;
    std::vector<RayInterval> spans;
  };
  std::vector<Traced> traced(8000);
  for (std::size_t r = 0; r < traced.size(); ++r) {
    const Vec3d target = centres[pick(rng)] + Vec3d(u(rng), u(rng), u(rng)) * 20;
    Vec3d dir(u(rng), u(rng), u(rng));
    if (r % 50 == 0) dir = Vec3d(r % 100 ? 1 : 0, 0, r % 100 ? 0 : -1);
    traced[r] = {target - dir * 3000, dir, {}};
    // Every tenth ray starts at t = 0, as a camera inside the grid does; the others at 1e-9,
    // where VolumeHDDA's Ray::setTimes (which asserts t > 0) can follow.
    walker.spans(traced[r].eye, dir, r % 10 ? 1e-9 : 0, 6000, traced[r].spans);
  }
  // Before the truth's walk: VolumeHDDA's default accessor caches leaves and so allocates the
  // partial leaves' buffers (LeafBuffer::data()).
  for (auto leaf = grid->tree().cbeginLeaf(); leaf; ++leaf)
    if (leaf->isEmpty()) {
      EXPECT_TRUE(leaf->buffer().empty()) << "a partial leaf got values";
    }
  int hit = 0;
  for (std::size_t r = 0; r < traced.size(); ++r) {
    const std::vector<RayInterval>& got = traced[r].spans;
    const std::vector<RayInterval> want =
        volumeHddaSpans(grid->tree(), traced[r].eye, traced[r].dir, 1e-9, 6000);
    hit += !want.empty();
    ASSERT_EQ(got.size(), want.size()) << r;
    for (std::size_t s = 0; s < got.size(); ++s) {
      EXPECT_NEAR(got[s].t0, want[s].t0, 1e-9 * 6000) << r;
      EXPECT_NEAR(got[s].t1, want[s].t1, 1e-9 * 6000) << r;
    }
  }
  EXPECT_GT(hit, int(traced.size()) / 3);
}

TEST(LeafSamples, ReadLikeOpenVdbsBoxSamplerAcrossLeafFacesEdgesAndCorners) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.5f);  // a background other than 0
  auto acc = grid->getAccessor();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> value(-2, 3);
  // Leaves side by side in x, in y and in z, one diagonal, and gaps where no leaf is.
  for (const openvdb::Coord origin :
       {openvdb::Coord(-8, -8, -8), openvdb::Coord(0, -8, -8), openvdb::Coord(-8, 0, -8),
        openvdb::Coord(0, -8, 0), openvdb::Coord(0, 0, 0), openvdb::Coord(8, 8, 0)})
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) acc.setValue(origin.offsetBy(i, j, k), value(rng));
  LeafSamples samples(grid->background(), grid, 0);
  for (auto leaf = grid->tree().cbeginLeaf(); leaf; ++leaf)
    samples.addLeaf(leaf->origin().x(), leaf->origin().y(), leaf->origin().z(),
                    leaf->buffer().data());
  EXPECT_EQ(samples.leafCount(), 6u);

  // Points on every cell kind: inside a leaf, on its faces, edges and corners (the fraction
  // near 0 and near 1 on either side of a leaf boundary), and in empty space.
  std::uniform_real_distribution<double> cell(-12, 20), fraction(0, 1);
  const double near[] = {0.0, 1e-9, 0.5, 1 - 1e-9};
  LeafSamples::Cache cache;
  auto truth = grid->getConstAccessor();
  int compared = 0;
  for (int n = 0; n < 20000; ++n) {
    Vec3d p;
    for (int a = 0; a < 3; ++a) {
      const double base = std::floor(cell(rng));
      p[a] = base + (n % 2 ? near[std::size_t(n / 2) % 4] : fraction(rng));
    }
    const double expected = openvdb::tools::BoxSampler::sample(truth, openvdb::Vec3R(p));
    Vec3d gradient;
    EXPECT_NEAR(samples.sample(p, cache), expected, 1e-5) << p;
    EXPECT_NEAR(samples.sample(p, gradient, cache), expected, 1e-5) << p;
    ++compared;
  }
  EXPECT_EQ(compared, 20000);
  // Far from every leaf the background, exactly.
  EXPECT_EQ(samples.sample(Vec3d(400.5, -300.25, 77.75), cache), 0.5);
}

// The leaf index against a std::map of what the test added: thousands of leaves (the table
// grows from 16 slots, and neighbouring keys collide), negative origins, a repeat refused.
TEST(LeafSamples, TheIndexFindsEveryLeafAddedAndOnlyThose) {
  LeafSamples samples(-1.5f, nullptr, 0);
  std::map<std::array<int, 3>, std::vector<float>> leaves;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coord(-40, 40);
  while (leaves.size() < 3000) {
    const std::array<int, 3> origin{8 * coord(rng), 8 * coord(rng), 8 * coord(rng)};
    if (leaves.count(origin)) continue;
    std::vector<float>& values = leaves[origin];
    values.assign(LeafSamples::kLeafValues, float(leaves.size()));
    samples.addLeaf(origin[0], origin[1], origin[2], values.data());
  }
  EXPECT_EQ(samples.leafCount(), 3000u);
  const auto& [first, firstValues] = *leaves.begin();
  EXPECT_THROW(samples.addLeaf(first[0], first[1], first[2], firstValues.data()), std::logic_error);
  EXPECT_EQ(samples.leafCount(), 3000u);

  std::set<std::array<int, 3>> listed;
  samples.forEachLeafOrigin([&](int i, int j, int k) {
    EXPECT_TRUE(listed.insert({i, j, k}).second);
  });
  EXPECT_EQ(listed.size(), leaves.size());
  for (const auto& [origin, values] : leaves) EXPECT_TRUE(listed.count(origin));

  // A cell inside each leaf reads that leaf's value; every other origin in the box reads the
  // background, exactly.
  LeafSamples::Cache cache;
  int empty = 0;
  for (int x = -40; x <= 40; x += 3)
    for (int y = -40; y <= 40; y += 3)
      for (int z = -40; z <= 40; ++z) {
        const std::array<int, 3> origin{8 * x, 8 * y, 8 * z};
        const auto it = leaves.find(origin);
        const Vec3d p(origin[0] + 2.25, origin[1] + 3.5, origin[2] + 4.75);
        if (it == leaves.end()) {
          ++empty;
          ASSERT_EQ(samples.sample(p, cache), -1.5) << p;
        } else {
          ASSERT_EQ(samples.sample(p, cache), it->second[0]) << p;
        }
      }
  EXPECT_GT(empty, 50000);
}

}  // namespace
}  // namespace fieldray
