// The structure walk of fieldray/io/vdb/vdb_check.h. It follows OpenVDB's own readers byte for byte
// (Archive, GridDescriptor, MetaMap, RootNode/InternalNode/LeafNode::readTopology and readBuffers,
// and io::readCompressedValues) for file format 222 and later, reading only sizes, masks and flags;
// no value is decoded and nothing proportional to a claimed size is allocated. Written by hand
// because OpenVDB has no validating reader and no Debian package offers one.
#include <openvdb/io/Compression.h>
#include <openvdb/io/GridDescriptor.h>
#include <openvdb/math/Maps.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <bitset>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include "fieldray/util/error.h"
#include "vdb_impl.h"

namespace fieldray::vdb {

void initializeOpenVdb() {
  static std::once_flag once;  // the registry is OpenVDB's own global state
  std::call_once(once, [] {
    openvdb::initialize();
    openvdb::Metadata::unregisterType(openvdb::io::DelayedLoadMetadata::staticTypeName());
  });
}

namespace {

/// Reads little-endian fields from the file within [position, end), throwing InputError with
/// the byte offset on anything that would run past `end`. Buffered by hand in chunks of 1 MiB:
/// the walk skips every leaf's values, and std::ifstream's seekg drops its buffer and calls
/// lseek each time (0.12 s, a sixth of the sparse cloud's load, issue #30); a skip within the
/// chunk here is an addition.
class Reader {
 public:
  Reader(const std::string& file, const std::string& jsonPath, std::int64_t size)
      : file_(file), jsonPath_(jsonPath), in_(file, std::ios::binary), end_(size), size_(size) {
    if (!in_) throw InputError(file, jsonPath, "cannot open file");
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_, jsonPath_,
                     "not a valid VDB file: " + what + " (at byte " + std::to_string(pos_) + ")");
  }
  std::int64_t position() const { return pos_; }
  std::int64_t left() const { return end_ - pos_; }
  void limit(std::int64_t end) { end_ = end; }
  void seek(std::int64_t pos) {
    if (pos < 0 || pos > end_) fail("offset " + std::to_string(pos) + " outside the grid");
    pos_ = pos;
  }
  void need(std::int64_t bytes, const char* what) const {
    if (bytes < 0 || bytes > left())
      fail(std::string(what) + " of " + std::to_string(bytes) + " bytes runs past its end (" +
           std::to_string(left()) + " left)");
  }
  void skip(std::int64_t bytes, const char* what) {
    need(bytes, what);
    seek(pos_ + bytes);
  }
  void read(void* out, std::int64_t bytes, const char* what) {
    need(bytes, what);
    copyOut(static_cast<char*>(out), bytes, what);
  }
  template <class T>
  T value(const char* what) {
    T v{};
    read(&v, sizeof v, what);
    return v;
  }
  /// OpenVDB's readString: a 32-bit length, then the characters.
  std::string string(const char* what, std::uint32_t maxLength = 1u << 20) {
    const auto length = value<std::uint32_t>(what);
    if (length > maxLength)
      fail(std::string(what) + " claims " + std::to_string(length) + " bytes");
    std::string s(length, '\0');
    read(s.data(), length, what);
    return s;
  }
  /// Up to `bytes` of the file from the position on (past the limit too), unconsumed.
  std::string peek(std::int64_t bytes) {
    std::string s(std::size_t(std::max<std::int64_t>(0, std::min(bytes, size_ - pos_))), '\0');
    const std::int64_t start = pos_;
    copyOut(s.data(), std::int64_t(s.size()), "bytes");
    pos_ = start;
    return s;
  }

 private:
  /// Copies `bytes` from the position on (within the file) and moves past them.
  void copyOut(char* to, std::int64_t bytes, const char* what) {
    while (bytes > 0) {
      const std::int64_t n = std::min(bytes, buffered(what));
      std::copy_n(chunk_.data() + (pos_ - chunkStart_), n, to);
      to += n;
      pos_ += n;
      bytes -= n;
    }
  }

  /// Bytes of the chunk from the position on, reading the chunk that starts there if none.
  std::int64_t buffered(const char* what) {
    if (pos_ < chunkStart_ || pos_ >= chunkStart_ + chunkLength_) {
      in_.clear();
      in_.seekg(pos_);
      chunk_.resize(kChunk);
      in_.read(chunk_.data(), kChunk);
      chunkStart_ = pos_;
      chunkLength_ = in_.gcount();
      if (chunkLength_ <= 0) fail(std::string("cannot read ") + what);
    }
    return chunkStart_ + chunkLength_ - pos_;
  }

  static constexpr std::int64_t kChunk = 1 << 16;
  std::string file_, jsonPath_;
  std::ifstream in_;
  std::vector<char> chunk_;
  std::int64_t chunkStart_ = 0, chunkLength_ = 0;
  std::int64_t pos_ = 0, end_, size_;
};

/// A MetaMap: a count, then (name, type name, 32-bit size, bytes). A registered fixed-size type
/// must claim its own size, since OpenVDB reads sizeof(T) whatever the item says.
void checkMetaMap(Reader& r, bool* halfFloat = nullptr) {
  const auto count = r.value<std::uint32_t>("metadata count");
  if (std::int64_t(count) * 12 > r.left()) r.fail("metadata count " + std::to_string(count));
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::string name = r.string("metadata name", 1 << 16);
    const std::string type = r.string("metadata type", 256);
    // MetaMap::insertMeta throws on an empty name; refusing it here keeps the walk's verdict
    // and OpenVDB's the same.
    if (name.empty()) r.fail("metadata item " + std::to_string(i) + " has an empty name");
    const auto bytes = r.value<std::uint32_t>("metadata size");
    r.need(bytes, "metadata value");
    if (type != "string" && openvdb::Metadata::isRegisteredType(type)) {
      const auto sized = openvdb::Metadata::createMetadata(type);
      if (sized->size() != bytes)
        r.fail("metadata \"" + name + "\" of type " + type + " claims " + std::to_string(bytes) +
               " bytes, not " + std::to_string(sized->size()));
    }
    if (type == "bool") {  // a byte other than 0 or 1 would be undefined as a C++ bool
      const auto flag = r.value<std::uint8_t>("metadata value");
      if (flag > 1) r.fail("metadata \"" + name + "\" is a bool of value " + std::to_string(flag));
      // GridBase::saveFloatAsHalf() is this item (readMeta clears the descriptor's flag).
      if (halfFloat && name == openvdb::GridBase::META_SAVE_HALF_FLOAT) *halfFloat = flag;
    } else {
      r.skip(bytes, "metadata value");
    }
  }
}

/// The UUID: Archive reads it with boost's formatted `operator>>`, which skips whitespace and
/// stops at the first character out of place, so anything but the exact 36-character form
/// (hex digits, hyphens after 8, 12, 16 and 20 of them) would move OpenVDB's reading position
/// away from this walk's, or leave the stream failed with every later read returning zeros.
void checkUuid(Reader& r) {
  char text[36];
  r.read(text, sizeof text, "UUID");
  for (int i = 0; i < 36; ++i) {
    const bool hyphen = i == 8 || i == 13 || i == 18 || i == 23;
    const bool ok = hyphen ? text[i] == '-' : std::isxdigit(static_cast<unsigned char>(text[i]));
    if (!ok) r.fail("the file's UUID is not 36 characters of the form 8-4-4-4-12 hex digits");
  }
}

/// The bits of a node mask of `bits` bits, read from the file.
std::vector<std::uint64_t> readMask(Reader& r, std::size_t bits, const char* what) {
  std::vector<std::uint64_t> words(bits / 64);
  r.read(words.data(), std::int64_t(words.size() * 8), what);
  return words;
}

std::size_t countOn(const std::vector<std::uint64_t>& mask) {
  std::size_t n = 0;
  for (std::uint64_t w : mask) n += std::bitset<64>(w).count();
  return n;
}

/// What io::readCompressedValues reads for `count` values, `active` of them on in the node's
/// value mask: a metadata byte, up to
/// two inactive values, a selection mask, then the values, raw or as one zip or blosc block
/// whose 64-bit size must fit (a negative size means raw bytes, which must be exactly the
/// values' size: OpenVDB reads them before comparing).
void checkCompressedValues(Reader& r, std::uint32_t compression, std::size_t count,
                           std::size_t active, bool half) {
  const auto metadata = r.value<std::int8_t>("node metadata");
  if (metadata < 0 || metadata > 6) r.fail("unknown node metadata " + std::to_string(metadata));
  if (metadata == 2 || metadata == 4 || metadata == 5)
    r.skip(metadata == 5 ? 8 : 4, "inactive values");  // sizeof(float), even for half grids
  if (metadata == 3 || metadata == 4 || metadata == 5)
    r.skip(std::int64_t(count / 8), "selection mask");
  const bool maskCompressed = compression & openvdb::io::COMPRESS_ACTIVE_MASK;
  const std::size_t values = maskCompressed && metadata != 6 ? active : count;
  // HalfWriter (and HalfReader) skip an empty buffer entirely, block size included: a half
  // grid's internal node with no active tile stores nothing after its masks.
  if (half && values == 0) return;
  const std::int64_t bytes = std::int64_t(values) * (half ? 2 : 4);
  if (!(compression & (openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ZIP))) {
    r.skip(bytes, "node values");
    return;
  }
  const auto stored = r.value<std::int64_t>("compressed block size");
  if (stored <= 0) {
    // −stored in unsigned arithmetic: a claim of −2^63 has no signed negation (a UBSan finding).
    const std::uint64_t claimed = 0 - std::uint64_t(stored);
    if (claimed != std::uint64_t(bytes))
      r.fail("an uncompressed block of " + std::to_string(claimed) + " bytes where " +
             std::to_string(bytes) + " are expected");
    r.skip(bytes, "node values");
    return;
  }
  r.need(stored, "compressed block");
  if (compression & openvdb::io::COMPRESS_BLOSC) {
    // blosc_decompress trusts its header: its sizes must be this block's.
    std::uint32_t header[4] = {0, 0, 0, 0};
    if (stored < 16) r.fail("a blosc block shorter than its header");
    r.read(header, 16, "blosc header");
    if (header[1] != std::uint32_t(bytes) || header[3] != std::uint32_t(stored))
      r.fail("a blosc block whose header does not match its size");
    r.skip(stored - 16, "compressed block");
  } else {
    r.skip(stored, "compressed block");
  }
}

/// The tree of a float grid: topology (which must end exactly at blockPos), then each leaf's
/// buffer in the order RootNode::readBuffers visits them (root children by origin, then each
/// node's children in mask order; which must end exactly at endPos). Where the topology and
/// each leaf's buffer start goes to `layout`.
void checkFloatTree(Reader& r, std::uint32_t compression, bool half, std::int64_t blockPos,
                    std::int64_t endPos, FloatGridLayout& layout) {
  using Leaf = openvdb::FloatTree::LeafNodeType;
  using Lower = openvdb::FloatTree::RootNodeType::ChildNodeType::ChildNodeType;
  using Upper = openvdb::FloatTree::RootNodeType::ChildNodeType;
  r.limit(blockPos);
  layout.topologyPos = r.position();
  // TreeBase::readTopology: a buffer count, 1 since OpenVDB 2 (other counts only warn there).
  if (r.value<std::int32_t>("buffer count") != 1) r.fail("a tree with other than one buffer");
  r.skip(4, "background");  // sizeof(float) even for half grids
  const auto tiles = r.value<std::uint32_t>("tile count");
  const auto children = r.value<std::uint32_t>("child count");
  if (std::int64_t(tiles) * 17 > r.left()) r.fail("tile count " + std::to_string(tiles));
  const std::int64_t upperBytes = 12 + 2 * Upper::NUM_VALUES / 8 + 1;
  if (std::int64_t(children) * upperBytes > r.left())
    r.fail("child count " + std::to_string(children));
  std::set<std::array<std::int32_t, 3>> origins;
  auto origin = [&](const char* what) {
    std::array<std::int32_t, 3> o{};
    r.read(o.data(), 12, what);
    for (std::int32_t c : o)
      if (c % std::int32_t(Upper::DIM) != 0) r.fail(std::string(what) + " not on the node grid");
    if (!origins.insert(o).second) r.fail(std::string(what) + " given twice");
    return o;
  };
  for (std::uint32_t t = 0; t < tiles; ++t) {
    origin("tile origin");
    r.skip(4, "tile value");
    if (r.value<std::uint8_t>("tile state") > 1) r.fail("a tile state that is not a bool");
  }
  // Per root child, its leaves' active counts in topology order (counts, not masks: 2 bytes
  // a leaf where a mask was a 64-byte allocation).
  std::map<std::array<std::int32_t, 3>, std::vector<std::uint16_t>> leafCounts;
  for (std::uint32_t c = 0; c < children; ++c) {
    auto& leaves = leafCounts[origin("child origin")];
    const auto upperChildren = readMask(r, Upper::NUM_VALUES, "node child mask");
    const auto upperValues = readMask(r, Upper::NUM_VALUES, "node value mask");
    checkCompressedValues(r, compression, Upper::NUM_VALUES, countOn(upperValues), half);
    const std::size_t lowers = countOn(upperChildren);
    for (std::size_t u = 0; u < lowers; ++u) {
      const auto lowerChildren = readMask(r, Lower::NUM_VALUES, "node child mask");
      const auto lowerValues = readMask(r, Lower::NUM_VALUES, "node value mask");
      checkCompressedValues(r, compression, Lower::NUM_VALUES, countOn(lowerValues), half);
      const std::size_t n = countOn(lowerChildren);
      if (std::int64_t(n) * Leaf::NUM_VALUES / 8 > r.left()) r.fail("leaf count");
      for (std::size_t l = 0; l < n; ++l) {
        std::uint64_t mask[Leaf::NUM_VALUES / 64];
        r.read(mask, sizeof mask, "leaf value mask");
        std::uint16_t active = 0;
        for (std::uint64_t w : mask) active += std::uint16_t(std::bitset<64>(w).count());
        leaves.push_back(active);
      }
    }
  }
  if (r.position() != blockPos)
    r.fail("the topology ends " + std::to_string(blockPos - r.position()) +
           " bytes before the grid's buffers start");
  r.limit(endPos);
  for (const auto& [key, leaves] : leafCounts)  // std::map: OpenVDB's root table order
    for (const std::uint16_t active : leaves) {
      layout.leafPos.push_back(r.position());
      r.skip(Leaf::NUM_VALUES / 8, "leaf value mask");
      checkCompressedValues(r, compression, Leaf::NUM_VALUES, active, half);
    }
  if (r.position() != endPos)
    r.fail("the buffers end " + std::to_string(endPos - r.position()) +
           " bytes before the grid's end");
}

}  // namespace

FileLayout checkFile(const std::string& file, const std::string& jsonPath) {
  initializeOpenVdb();
  FileLayout layout;
  std::error_code ec;
  const auto size = std::int64_t(std::filesystem::file_size(file, ec));
  if (ec) throw InputError(file, jsonPath, "cannot read the file");
  Reader r(file, jsonPath, size);
  try {
    // The header as OpenVDB's Archive writes it.
    if (size < 8 || r.value<std::int64_t>("magic") != openvdb::OPENVDB_MAGIC)
      r.fail("no VDB header");
    const auto fileVersion = r.value<std::uint32_t>("file version");
    if (fileVersion < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION)
      r.fail("file format " + std::to_string(fileVersion) +
             " is older than 222 (OpenVDB 2): re-save it with a current OpenVDB");
    if (fileVersion > openvdb::OPENVDB_FILE_VERSION)
      r.fail("file format " + std::to_string(fileVersion) + " is newer than this OpenVDB reads");
    layout.fileVersion = fileVersion;
    layout.libraryMajor = r.value<std::uint32_t>("library version");
    layout.libraryMinor = r.value<std::uint32_t>("library version");
    if (r.value<std::uint8_t>("grid offsets flag") != 1)
      r.fail("written as a stream without grid offsets, which fieldray does not read");
    checkUuid(r);
    checkMetaMap(r);
    const auto gridCount = r.value<std::int32_t>("grid count");
    if (gridCount < 0 || std::int64_t(gridCount) * 40 > r.left())
      r.fail("grid count " + std::to_string(gridCount));
    std::set<std::string> names;
    for (std::int32_t g = 0; g < gridCount; ++g) {
      // GridDescriptor::read.
      const std::string name = r.string("grid name", 1 << 16);
      std::string type = r.string("grid type", 256);
      const std::string parent = r.string("instance parent", 1 << 16);
      const std::string suffix = "_HalfFloat";  // GridDescriptor's, not in a public header
      if (type.size() > suffix.size() &&
          type.compare(type.size() - suffix.size(), suffix.size(), suffix) == 0)
        type.resize(type.size() - suffix.size());
      if (!openvdb::GridBase::isRegistered(type)) r.fail("unknown grid type \"" + type + "\"");
      if (!names.insert(name).second) r.fail("grid \"" + name + "\" given twice");
      if (!parent.empty() && !names.count(parent))
        r.fail("grid \"" + name + "\" instances \"" + parent + "\", which comes before it nowhere");
      const auto gridPos = r.value<std::int64_t>("grid offset");
      auto blockPos = r.value<std::int64_t>("buffer offset");
      const auto endPos = r.value<std::int64_t>("end offset");
      // An instance has no tree, and Archive::writeGridInstance leaves its buffer offset 0:
      // its metadata and transform run to its end.
      if (!parent.empty() && blockPos == 0) blockPos = endPos;
      if (!(gridPos == r.position() && gridPos <= blockPos && blockPos <= endPos))
        r.fail("grid \"" + name + "\" has inconsistent byte offsets");
      if (endPos > size)
        r.fail("grid \"" + name + "\" ends at byte " + std::to_string(endPos) +
               " but the file has " + std::to_string(size) + " bytes (truncated?)");
      // Archive::readGrid: compression, metadata, transform, then topology and buffers.
      r.limit(blockPos);
      const auto compression = r.value<std::uint32_t>("grid compression");
      if (compression & ~std::uint32_t(7)) r.fail("unknown compression flags");
      bool half = false;
      checkMetaMap(r, &half);
      const std::string map = r.string("transform type", 256);
      if (!openvdb::math::MapRegistry::isRegistered(map))
        r.fail("unknown transform \"" + map + "\"");
      // A frustum map reads a second map by name, unchecked; fieldray reads linear maps only.
      if (map == openvdb::math::NonlinearFrustumMap::mapType())
        r.fail("grid \"" + name + "\" has a non-linear (frustum) transform");
      // A map reads a fixed number of doubles: OpenVDB's own reader is safe here.
      std::istringstream transform(r.peek(1 << 16));  // a map is a few hundred bytes
      openvdb::math::MapRegistry::createMap(map)->read(transform);
      if (!transform) r.fail("the transform is truncated");
      const std::int64_t afterTransform = r.position() + std::int64_t(transform.tellg());
      if (afterTransform > blockPos) r.fail("the transform runs into the grid's buffers");
      r.seek(afterTransform);
      if (parent.empty() && type == openvdb::FloatGrid::gridType()) {
        FloatGridLayout& grid = layout.floatGrids[openvdb::io::GridDescriptor::nameAsString(name)];
        grid.compression = compression;
        grid.half = half;
        checkFloatTree(r, compression, half, blockPos, endPos, grid);
        grid.endPos = endPos;
      }
      r.limit(size);
      r.seek(endPos);
    }
  } catch (const openvdb::Exception& e) {
    r.fail(e.what());
  }
  return layout;
}

}  // namespace fieldray::vdb
