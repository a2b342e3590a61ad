// A VDB file checked against itself before OpenVDB reads it. OpenVDB trusts every count and
// length in a file: a flipped bit becomes a 4 GiB string, a loop over 4 billion missing tiles,
// a zip block read past its buffer, a truncated grid read as empty. So fieldray walks the
// file's structure first (docs/design.md §13) — header, descriptors, metadata, and for float
// grids the whole tree: root tiles and children, internal and leaf masks, every compressed
// block's size — and refuses any size that does not fit the bytes that hold it. Only a file
// whose structure adds up exactly (topology ends at the descriptor's block offset, buffers at
// its end offset) is handed to OpenVDB. The walk lives in the VDB module (vdb_module.h,
// src/io/vdb/vdb_check.cpp).
#pragma once

#include <string>

namespace fieldray {

/// InputError naming `file` and `jsonPath` unless the file's structure adds up (above).
/// Float grids (Tree_float_5_4_3, full or half precision) are checked to the last byte; other
/// grid types up to their transform, which is all fieldray reads of them.
void checkVdbFile(const std::string& file, const std::string& jsonPath);

}  // namespace fieldray
