// Reading a float grid from a checked VDB file, its leaves decoded in parallel.
//
// io::File::readGrid decodes a grid's leaf buffers one after another on one thread
// (Tree::readBuffers), and that is most of a sparse grid's load: issue #30 profiled 0.26 s of
// the 300 clouds' 0.49 s there, blosc's allocations and an lseek per leaf (std::filebuf's
// tellg) included. Here OpenVDB's own readers do the same work, split up:
//   - File::readGridMetadata reads the grid's metadata and transform;
//   - Tree::readTopology reads its nodes and masks from a stream at the topology's start;
//   - LeafNode::readBuffers reads each leaf's values, on TBB's threads, each task from its own
//     in-memory stream over the byte range the structure check located (FileLayout);
//   - a clipped read then clips the tree as RootNode::readBuffers does after its children.
// Every stream is tagged as Archive::readGrid tags its own (format and library version,
// compression, half floats, the grid class, the background), so each reader takes the branches
// it takes in OpenVDB's read and the values are the same bits (VdbGridRead tests).
//
// Why not OpenVDB's delayed loading, which also decodes leaves in parallel, on demand: a leaf
// whose block does not decode leaves its buffer half loaded, and destroying the grid then
// corrupts the heap (found by fuzz_vdb). Here a leaf that fails holds an ordinary buffer, or
// none, and the error is the file's.
#include <openvdb/io/Compression.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <boost/iostreams/device/array.hpp>
#include <boost/iostreams/stream.hpp>
#include <fstream>
#include <vector>

#include "fieldray/util/error.h"
#include "vdb_impl.h"

namespace fieldray::vdb {
namespace {

using Leaf = openvdb::FloatTree::LeafNodeType;

/// Leaves a task decodes: about 64 to 128 KiB of blocks, which keeps a task's copy of its bytes
/// small and gives a 2-core machine hundreds of tasks to balance on the smallest clouds.
constexpr std::size_t kLeavesPerTask = 64;

/// Tags a stream over the file as Archive::readGrid tags its own before it reads the tree.
void tagStream(std::ios_base& stream, const FileLayout& file, const FloatGridLayout& layout,
               const openvdb::FloatGrid& grid) {
  openvdb::io::setVersion(stream, openvdb::VersionId(file.libraryMajor, file.libraryMinor),
                          file.fileVersion);
  openvdb::io::setDataCompression(stream, layout.compression);
  openvdb::io::setHalfFloat(stream, layout.half);
  openvdb::io::setGridClass(stream, grid.getGridClass());
}

/// A thread's file handle and the bytes of its current task, kept across its tasks, so that a
/// task opens nothing and allocates little besides its leaves' own buffers.
struct TaskScratch {
  explicit TaskScratch(const std::string& file) : in(file, std::ios::binary) {}
  std::ifstream in;
  std::vector<char> bytes;
};

/// Reads leaves [range) of `leaves`, whose blocks lie back to back in the file from
/// layout.leafPos[range.begin()], clipped to `clip` (an index box; everything when infinite).
void readLeafBuffers(const std::string& file, const std::string& jsonPath,
                     const FileLayout& fileLayout, const FloatGridLayout& layout,
                     const openvdb::FloatGrid& grid, const std::vector<Leaf*>& leaves,
                     const tbb::blocked_range<std::size_t>& range, const openvdb::CoordBBox& clip,
                     TaskScratch& scratch) {
  const std::int64_t begin = layout.leafPos[range.begin()];
  const std::int64_t end =
      range.end() < leaves.size() ? layout.leafPos[range.end()] : layout.endPos;
  std::vector<char>& bytes = scratch.bytes;
  bytes.resize(std::size_t(end - begin));
  std::ifstream& in = scratch.in;
  in.clear();
  in.seekg(begin);
  in.read(bytes.data(), std::streamsize(bytes.size()));
  if (in.gcount() != std::streamsize(bytes.size()))
    throw InputError(file, jsonPath, "cannot read the leaf values (did the file change?)");
  boost::iostreams::stream<boost::iostreams::array_source> values(bytes.data(), bytes.size());
  tagStream(values, fileLayout, layout, grid);
  // RootNode::readTopology leaves the tree's background on its stream for the leaves' readers.
  openvdb::io::setGridBackgroundValuePtr(values, &grid.tree().background());
  for (std::size_t l = range.begin(); l < range.end(); ++l)
    leaves[l]->readBuffers(values, clip, layout.half);
  if (!values || std::int64_t(values.tellg()) != end - begin)
    throw InputError(file, jsonPath,
                     "not a valid VDB file: the leaves at bytes " + std::to_string(begin) + " to " +
                         std::to_string(end) + " do not read as their sizes say");
}

}  // namespace

openvdb::GridBase::Ptr readCheckedGrid(openvdb::io::File& open, const std::string& name,
                                       const FileLayout& fileLayout, const std::string& jsonPath,
                                       const openvdb::BBoxd* worldClip, bool topologyOnly) {
  const auto laidOut = fileLayout.floatGrids.find(name);
  if (laidOut == fileLayout.floatGrids.end())  // not a float grid, or an instance
    return worldClip ? open.readGrid(name, *worldClip) : open.readGrid(name);
  const FloatGridLayout& layout = laidOut->second;
  const std::string& file = open.filename();
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(open.readGridMetadata(name));
  if (!grid) throw InputError(file, jsonPath, "grid \"" + name + "\" is not a float grid");
  grid->setSaveFloatAsHalf(layout.half);

  std::ifstream topology(file, std::ios::binary);
  topology.seekg(layout.topologyPos);
  tagStream(topology, fileLayout, layout, *grid);
  grid->readTopology(topology);
  const std::int64_t topologyEnd = layout.leafPos.empty() ? layout.endPos : layout.leafPos[0];
  if (!topology || std::int64_t(topology.tellg()) != topologyEnd)
    throw InputError(file, jsonPath,
                     "not a valid VDB file: the topology of grid \"" + name +
                         "\" does not end where its buffers start");
  if (topologyOnly) return grid;  // the leaves hold masks and no values

  std::vector<Leaf*> leaves;
  leaves.reserve(layout.leafPos.size());
  for (auto leaf = grid->tree().beginLeaf(); leaf; ++leaf) leaves.push_back(leaf.getLeaf());
  if (leaves.size() != layout.leafPos.size())
    throw InputError(file, jsonPath,
                     "not a valid VDB file: grid \"" + name + "\" has " +
                         std::to_string(leaves.size()) + " leaves in its topology and " +
                         std::to_string(layout.leafPos.size()) + " in its buffers");
  // Grid::readBuffers(is, bbox)'s index box.
  const openvdb::CoordBBox clip = worldClip
                                      ? grid->constTransform().worldToIndexNodeCentered(*worldClip)
                                      : openvdb::CoordBBox::inf();
  tbb::enumerable_thread_specific<TaskScratch> scratch([&] { return TaskScratch(file); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), kLeavesPerTask),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      readLeafBuffers(file, jsonPath, fileLayout, layout, *grid, leaves, range,
                                      clip, scratch.local());
                    });
  // RootNode::readBuffers clips the root's tiles and prunes what its children's clipping left.
  if (worldClip) grid->tree().clip(clip);
  return grid;
}

}  // namespace fieldray::vdb
