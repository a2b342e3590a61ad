// ActiveSpans over an OpenVDB tree (fieldray/field/active_spans.h): OpenVDB's hierarchical DDA
// from the root's children down to the leaves, over a topology that the one-voxel dilation of
// the active voxels has grown: a bool tree of its own (the dense lattice's), or the grid's own
// tree with the leaves it reaches added (the sparse sampler's).
#include "vdb_active_spans.h"

#include <openvdb/math/DDA.h>
#include <openvdb/tools/Morphology.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace fieldray::vdb {
namespace {

using IndexRay = openvdb::math::Ray<double>;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;

/// The lower (128³) nodes' boxes of what the walk counts as hit inside them: their leaves and
/// active tiles, one past the last voxel (as Ray::clip reads a CoordBBox). A node with
/// neither has no entry.
template <class TreeT>
using LeafBoxes =
    std::unordered_map<const typename TreeT::RootNodeType::ChildNodeType::ChildNodeType*,
                       openvdb::CoordBBox>;

template <class TreeT>
LeafBoxes<TreeT> leafBoxes(const TreeT& tree) {
  using Lower = typename TreeT::RootNodeType::ChildNodeType::ChildNodeType;
  std::vector<const Lower*> nodes;
  tree.getNodes(nodes);
  LeafBoxes<TreeT> boxes;
  boxes.reserve(nodes.size());
  for (const Lower* node : nodes) {
    openvdb::CoordBBox box;
    for (auto leaf = node->cbeginChildOn(); leaf; ++leaf) box.expand(leaf->getNodeBoundingBox());
    for (auto tile = node->cbeginValueOn(); tile; ++tile)
      box.expand(openvdb::CoordBBox::createCube(tile.getCoord(), Lower::ChildNodeType::DIM));
    if (box.empty()) continue;
    box.max().offset(1);
    boxes.emplace(node, box);
  }
  return boxes;
}

/// The nodes' bounding box, one past its last voxel: every leaf and active tile lies inside, and
/// a ray clipped to it starts its walk where the first node can begin. Leaves count whether or
/// not they hold an active voxel (the dilation's added leaves hold none), so the box is not the
/// tree's active bounding box. The union of the lower nodes' boxes and of the tiles above them.
template <class TreeT>
openvdb::CoordBBox walkBox(const TreeT& tree, const LeafBoxes<TreeT>& boxes) {
  openvdb::CoordBBox box;
  for (const auto& node : boxes) box.expand(node.second);
  auto tile = tree.cbeginValueOn();
  tile.setMaxDepth(TreeT::ValueOnCIter::LEAF_DEPTH - 2);  // the root's and upper nodes' tiles
  for (; tile; ++tile) {
    openvdb::CoordBBox tileBox;
    tile.getBoundingBox(tileBox);
    tileBox.max().offset(1);
    box.expand(tileBox);
  }
  return box;
}

/// One thread's span walk. VolumeHDDA's three levels, with one step of ours between the last
/// two: OpenVDB's DDA over the root's children (4096³ cells) and over the lower nodes (128³),
/// and inside each lower node the ray enters, OpenVDB's leaf-level VolumeHDDA (8³ cells) over
/// the part of the ray in the node's LeafBoxes box only. Written by hand because VolumeHDDA
/// walks every leaf cell of every lower node it enters: on the sparse cloud most rays cross
/// nodes whose leaves they miss, and those steps were 57 % of the render (issue #30). A span
/// is cut where VolumeHDDA cuts one, at the first inactive cell; spans of neighbouring nodes
/// that meet (up to the clip's rounding) are joined, as VolumeHDDA's running span joins them.
template <class TreeT>
class VdbTraversal final : public ActiveSpans::Traversal {
 public:
  using Upper = typename TreeT::RootNodeType::ChildNodeType;
  using Lower = typename Upper::ChildNodeType;

  VdbTraversal(const TreeT& tree, const openvdb::CoordBBox& indexBox, const Vec3d& localOrigin,
               const LeafBoxes<TreeT>& boxes)
      : accessor_(tree), indexBox_(indexBox), localOrigin_(localOrigin), boxes_(boxes) {}

  void spans(const Vec3d& o, const Vec3d& d, double t0, double t1,
             std::vector<RayInterval>& out) override {
    out.clear();
    if (indexBox_.empty()) return;  // no leaf: the whole ray is background
    // The direction is left unnormalised so t stays the world ray parameter.
    IndexRay ray(o + localOrigin_, d, t0, t1);
    if (!ray.clip(indexBox_)) return;
    const double join = 1e-9 * std::max({1.0, std::abs(t0), std::abs(t1)});
    auto add = [&](double a, double b) {
      a = std::max(a, t0);
      b = std::min(b, t1);
      if (b <= a) return;
      if (!out.empty() && a <= out.back().t1 + join) {
        out.back().t1 = std::max(out.back().t1, b);
      } else {
        out.push_back({a, b});
      }
    };
    upper_.init(ray);
    do {
      if (!accessor_.template probeConstNode<Upper>(upper_.voxel())) {
        if (accessor_.isValueOn(upper_.voxel())) add(upper_.time(), upper_.next());
        continue;
      }
      // Rays made, not setTimes(): that asserts t > 0, and a camera inside the grid starts at 0.
      lower_.init(IndexRay(ray.eye(), ray.dir(), upper_.time(), upper_.next()));
      do {
        const Lower* node = accessor_.template probeConstNode<Lower>(lower_.voxel());
        if (!node) {
          if (accessor_.isValueOn(lower_.voxel())) add(lower_.time(), lower_.next());
          continue;
        }
        const auto box = boxes_.find(node);
        if (box == boxes_.end()) continue;
        IndexRay leafRay(ray.eye(), ray.dir(), lower_.time(), lower_.next());
        if (!leafRay.clip(box->second)) continue;
        leaves_.hits(leafRay, accessor_, hits_);
        for (const auto& span : hits_) add(span.t0, span.t1);
      } while (lower_.step());
    } while (upper_.step());
  }

 private:
  // Per thread: it caches the internal nodes last visited (levels 1 and 2), not the leaves. A
  // leaf cache reads the leaf's buffer pointer, and LeafBuffer::data() allocates the buffer of
  // a leaf that has none: the dilation's partial leaves got 2 KiB each during the render (the
  // sparse cloud's 4813: 9.6 MB and a third of the process's page faults). A DDA step visits
  // another leaf anyway. Unregistered (IsSafe false), as OpenVDB's intersector holds it: the
  // tree does not change while rays are walked.
  openvdb::tree::ValueAccessor2<const TreeT, false, 1, 2> accessor_;
  openvdb::CoordBBox indexBox_;
  Vec3d localOrigin_;
  const LeafBoxes<TreeT>& boxes_;
  openvdb::math::DDA<IndexRay, Upper::TOTAL> upper_;
  openvdb::math::DDA<IndexRay, Lower::TOTAL> lower_;
  openvdb::math::VolumeHDDA<TreeT, IndexRay, 0> leaves_;
  std::vector<IndexRay::TimeSpan> hits_;
};

template <class GridT>
class VdbActiveSpans final : public ActiveSpans {
 public:
  VdbActiveSpans(std::shared_ptr<const GridT> grid, const Vec3d& localOrigin)
      : grid_(std::move(grid)),
        boxes_(leafBoxes(grid_->tree())),
        indexBox_(walkBox(grid_->tree(), boxes_)),
        localOrigin_(localOrigin) {}

 protected:
  std::unique_ptr<Traversal> newTraversal() const override {
    return std::make_unique<VdbTraversal<typename GridT::TreeType>>(grid_->tree(), indexBox_,
                                                                    localOrigin_, boxes_);
  }

 private:
  std::shared_ptr<const GridT> grid_;  // shared by every thread's accessor, never copied
  LeafBoxes<typename GridT::TreeType> boxes_;
  openvdb::CoordBBox indexBox_;
  Vec3d localOrigin_;
};

/// Bit (dx+1) + 3 (dy+1) + 9 (dz+1) is set where an active voxel of `leaf` has one of its 26
/// neighbours in the leaf at offset (dx, dy, dz) · 8, and always for the leaf itself. A leaf's
/// mask is eight 64-bit words, one per x, bit 8 y + z: the x = 0 and x = 7 planes are words 0
/// and 7, the y = 0 and y = 7 rows bytes 0 and 7, the z = 0 and z = 7 columns every byte's
/// lowest and highest bit.
std::uint32_t reachedNeighbours(const FloatLeaf& leaf) {
  const auto& mask = leaf.getValueMask();
  openvdb::Index64 any = 0;
  for (openvdb::Index w = 0; w < 8; ++w) any |= mask.getWord<openvdb::Index64>(w);
  const openvdb::Index64 planeX[3] = {mask.getWord<openvdb::Index64>(0), any,
                                      mask.getWord<openvdb::Index64>(7)};
  constexpr openvdb::Index64 rowY[3] = {0xFFull, ~0ull, 0xFFull << 56};
  constexpr openvdb::Index64 columnZ[3] = {0x0101010101010101ull, ~0ull, 0x8080808080808080ull};
  std::uint32_t reached = 1u << 13;  // the leaf itself, as a topology union keeps it
  for (int dz = 0; dz < 3; ++dz)
    for (int dy = 0; dy < 3; ++dy)
      for (int dx = 0; dx < 3; ++dx)
        if (planeX[dx] & rowY[dy] & columnZ[dz]) reached |= 1u << (dx + 3 * dy + 9 * dz);
  return reached;
}

/// Calls fn(origin) for every leaf origin the one-voxel dilation of the tree's active voxels
/// reaches, the tree's own leaves included (some origins more than once). The tree has no
/// active tiles. The walk asks only which leaves exist, so this is the leaf set of OpenVDB's
/// voxel-by-voxel dilation (NN_FACE_EDGE_VERTEX, one step), read off the value masks at a
/// tenth of its time on the sparse cloud.
template <class Fn>
void forEachReachedLeaf(const openvdb::FloatTree& tree, Fn&& fn) {
  std::vector<const FloatLeaf*> leaves;
  leaves.reserve(tree.leafCount());
  tree.getNodes(leaves);
  std::vector<std::uint32_t> reached(leaves.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t l = r.begin(); l < r.end(); ++l)
                        reached[l] = reachedNeighbours(*leaves[l]);
                    });
  for (std::size_t l = 0; l < leaves.size(); ++l)
    for (int n = 0; n < 27; ++n)
      if (reached[l] >> n & 1)
        fn(leaves[l]->origin().offsetBy(8 * (n % 3 - 1), 8 * (n / 3 % 3 - 1), 8 * (n / 9 - 1)));
}

}  // namespace

openvdb::BoolGrid::Ptr dilatedTopology(const openvdb::FloatGrid& grid) {
  auto dilated = openvdb::BoolGrid::create(false);
  dilated->setTransform(grid.transform().copy());
  if (grid.tree().hasActiveTiles()) {  // OpenVDB's morphology expands the tiles too
    dilated->tree().topologyUnion(grid.tree());
    openvdb::tools::dilateActiveValues(dilated->tree(), 1, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                       openvdb::tools::EXPAND_TILES);
    return dilated;
  }
  openvdb::tree::ValueAccessor<openvdb::BoolTree> accessor(dilated->tree());
  forEachReachedLeaf(grid.tree(), [&](const openvdb::Coord& origin) {
    accessor.touchLeaf(origin)->setValuesOn();
  });
  return dilated;
}

std::size_t addDilatedLeaves(openvdb::FloatTree& tree) {
  const float background = tree.background();
  std::vector<openvdb::Coord> added;
  {
    openvdb::tree::ValueAccessor<const openvdb::FloatTree> accessor(tree);
    forEachReachedLeaf(tree, [&](const openvdb::Coord& origin) {
      if (!accessor.probeConstLeaf(origin)) added.push_back(origin);
    });
  }
  // Partial leaves: a mask and no value buffer, ~100 bytes each instead of 2 KiB (the sparse
  // cloud's 4813 were 10 MB of its peak). Their values must never be read, nor the tree probed
  // for writing (OpenVDB's non-const probe of a leaf allocates its buffer), nor a leaf cached
  // by an accessor (its cache calls LeafBuffer::data(), which allocates): only the walk's
  // const probes through cached internal nodes see them. Duplicates go by sorting, not by probing
  // the growing tree.
  std::sort(added.begin(), added.end());
  added.erase(std::unique(added.begin(), added.end()), added.end());
  for (const openvdb::Coord& origin : added)
    tree.addLeaf(new FloatLeaf(openvdb::PartialCreate(), origin, background, false));
  return added.size();
}

std::unique_ptr<ActiveSpans> makeActiveSpans(const openvdb::FloatGrid& grid,
                                             const openvdb::Coord& localOrigin) {
  return makeActiveSpans(openvdb::BoolGrid::ConstPtr(dilatedTopology(grid)), localOrigin);
}

std::unique_ptr<ActiveSpans> makeActiveSpans(openvdb::BoolGrid::ConstPtr dilated,
                                             const openvdb::Coord& localOrigin) {
  const Vec3d origin(localOrigin.x(), localOrigin.y(), localOrigin.z());
  return std::make_unique<VdbActiveSpans<openvdb::BoolGrid>>(std::move(dilated), origin);
}

std::unique_ptr<ActiveSpans> makeLeafActiveSpans(openvdb::FloatGrid::ConstPtr grid) {
  return std::make_unique<VdbActiveSpans<openvdb::FloatGrid>>(std::move(grid), Vec3d(0, 0, 0));
}

}  // namespace fieldray::vdb
