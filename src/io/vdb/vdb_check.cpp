#include "fieldray/io/vdb/vdb_check.h"

#include <openvdb/io/GridDescriptor.h>
#include <openvdb/io/io.h>
#include <openvdb/openvdb.h>

#include <filesystem>
#include <fstream>

#include "fieldray/util/error.h"

namespace fieldray {

void checkVdbFile(const std::string& file, const std::string& jsonPath) {
  std::error_code ec;
  const auto size = std::int64_t(std::filesystem::file_size(file, ec));
  if (ec) throw InputError(file, jsonPath, "cannot read the file");
  std::ifstream in(file, std::ios::binary);
  auto fail = [&](const std::string& what) {
    throw InputError(file, jsonPath, "not a valid VDB file: " + what);
  };
  // The header as OpenVDB's Archive writes it (file format 211 and later).
  std::int64_t magic = 0;
  std::uint32_t fileVersion = 0, major = 0, minor = 0;
  in.read(reinterpret_cast<char*>(&magic), sizeof magic);
  in.read(reinterpret_cast<char*>(&fileVersion), sizeof fileVersion);
  if (!in || magic != openvdb::OPENVDB_MAGIC) fail("no VDB header");
  if (fileVersion < 211 || fileVersion > 10000) fail("unknown file format version");
  in.read(reinterpret_cast<char*>(&major), sizeof major);
  in.read(reinterpret_cast<char*>(&minor), sizeof minor);
  char hasGridOffsets = 1;
  if (fileVersion >= 212) in.read(&hasGridOffsets, 1);
  if (fileVersion >= openvdb::OPENVDB_FILE_VERSION_SELECTIVE_COMPRESSION &&
      fileVersion < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION) {
    char compressed;
    in.read(&compressed, 1);
  }
  char uuid[36];
  in.read(uuid, fileVersion >= openvdb::OPENVDB_FILE_VERSION_BOOST_UUID ? 36 : 16);
  if (!in) fail("the header is truncated");
  if (!hasGridOffsets) return;
  openvdb::io::setVersion(in, openvdb::VersionId(major, minor), fileVersion);
  try {
    openvdb::MetaMap fileMetadata;
    fileMetadata.readMeta(in);
    std::int32_t gridCount = -1;
    in.read(reinterpret_cast<char*>(&gridCount), sizeof gridCount);
    if (!in || gridCount < 0 || gridCount > 100000) fail("bad grid count");
    for (std::int32_t g = 0; g < gridCount; ++g) {
      openvdb::io::GridDescriptor descriptor;
      descriptor.read(in);
      if (!in) fail("grid descriptor " + std::to_string(g) + " is truncated");
      const std::int64_t gridPos = descriptor.getGridPos(), blockPos = descriptor.getBlockPos(),
                         endPos = descriptor.getEndPos();
      if (!(gridPos > 0 && gridPos <= blockPos && blockPos <= endPos))
        fail("grid \"" + descriptor.gridName() + "\" has inconsistent byte offsets");
      if (endPos > size)
        fail("grid \"" + descriptor.gridName() + "\" ends at byte " + std::to_string(endPos) +
             " but the file has " + std::to_string(size) + " bytes (truncated?)");
      in.seekg(endPos);
      if (!in) fail("cannot seek to the end of grid \"" + descriptor.gridName() + "\"");
    }
  } catch (const openvdb::Exception& e) {
    fail(e.what());
  } catch (const std::bad_alloc&) {
    fail("a header field claims more memory than the file can hold");
  } catch (const std::length_error&) {
    fail("a header field has an impossible length");
  }
}

}  // namespace fieldray
