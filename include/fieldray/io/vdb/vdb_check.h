// A VDB file checked against itself before OpenVDB reads it. OpenVDB reads
// a truncated file without complaint (the missing leaves simply stay empty), so every grid
// descriptor's byte range is compared with the file's size first.
#pragma once

#include <string>

namespace fieldray {

/// InputError naming `file` and `jsonPath` unless the header parses and every grid's data ends
/// within the file. Files without grid offsets (written as a stream) pass unchecked.
void checkVdbFile(const std::string& file, const std::string& jsonPath);

}  // namespace fieldray
