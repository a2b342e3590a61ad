// OpenEXR files written through OpenEXR itself, in the core rather than the image module
// (image_codec.h): a render to .exr loaded OpenImageIO's ~250 shared libraries only to hand
// the pixels to OpenEXR, doubling the process (docs/design.md §6, "Start-up"). OpenEXR is
// four small libraries. Reading images, and every other format, stays with OpenImageIO.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace fieldray {

/// What an EXR file holds: float32 channels, interleaved per pixel, rows top first, ZIP
/// compressed (16 rows a block, as OpenImageIO's "zip", at zlib's fastest level), with string
/// and integer attributes.
struct ExrLayout {
  int width = 0, height = 0;
  std::vector<std::string> channelNames;  ///< one per interleaved value of a pixel
  std::vector<std::pair<std::string, std::string>> strings;
  std::vector<std::pair<std::string, int>> ints;
};

/// The bytes of the EXR file of `pixels` (width × height × channels floats), compressed on
/// `threads` threads. Returns "" or what failed.
std::string encodeExrFile(const ExrLayout& layout, const float* pixels, int threads,
                          std::vector<unsigned char>& file);

}  // namespace fieldray
