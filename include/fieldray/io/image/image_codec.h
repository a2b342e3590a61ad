// The image module's interface (docs/design.md §6, "Start-up"). Everything fieldray does with
// OpenImageIO — writing EXR, TIFF and JPEG files, reading images, drawing legend and sweep
// labels — lives in a separate shared object, `libfieldray_image.so`, opened with dlopen
// the first time an image is touched. Debian's libOpenImageIO brings ~250 shared libraries and
// ~90k symbol relocations, bound at load: linked into the binary it cost every process
// (`--version`, `info`, a 64² render) 0.25–0.4 s before `main`. Only plain C++ types cross the
// boundary, so the module and the core share nothing but this header, and the module never
// throws: each call returns "" or what failed, and the core turns that into its own errors.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace fieldray {

/// An image's layout and attributes, as written or as read. Pixels are interleaved, top row
/// first, `channels` per pixel.
struct CodecImage {
  int width = 0, height = 0, channels = 0;
  bool eightBit = false;                  ///< uint8 samples; otherwise float32
  std::vector<std::string> channelNames;  ///< empty: the format's default (R, G, B)
  std::string compression;                ///< the format's compression name, "" for its default
  std::vector<std::pair<std::string, std::string>> strings;  ///< string attributes
  std::vector<std::pair<std::string, int>> ints;             ///< integer attributes
};

/// One label drawn into a float RGB image.
struct CodecText {
  int x = 0, y = 0, size = 12;  ///< the text's anchor (baseline) and height in pixels
  std::string text, font;       ///< font: a file, or "" for OpenImageIO's default search
  float color[3] = {1, 1, 1};
  int align = -1;  ///< -1: x is the left end, 0: the centre, 1: the right end
};

class ImageCodec {
 public:
  virtual ~ImageCodec() = default;

  /// Writes `pixels` (layout `image`) to `file` in the format `formatPath`'s extension names,
  /// then reads the file back whole, so a write that failed silently (a full disk, a file-size
  /// limit) is reported.
  virtual std::string writeVerified(const std::string& file, const std::string& formatPath,
                                    const CodecImage& image, const void* pixels) const = 0;

  /// Reads a whole image as float32 with its string and integer attributes; an image of more
  /// than `maxPixels` pixels is refused before its pixels are read.
  virtual std::string read(const std::string& file, std::size_t maxPixels, CodecImage& image,
                           std::vector<float>& pixels) const = 0;

  /// Draws `text` into the width × height float RGB image `rgb` (nothing when no font is found).
  virtual void drawText(float* rgb, int width, int height, const CodecText& text) const = 0;
};

/// The module's entry point, `extern "C" const ImageCodec* fieldray_image_codec(const char*
/// buildToken)`: the codec when the token is the module's own build's, else null
/// (util/plugin_module.h).
inline constexpr const char* kImageCodecEntry = "fieldray_image_codec";
inline constexpr const char* kImageModuleFile = "libfieldray_image.so";

/// The codec, loading the module on first use (thread-safe): from the folder of the binary or
/// Python module that holds this code, then its ../lib/fieldray, then the build tree it was
/// built in. Throws std::runtime_error naming the places tried when none loads.
const ImageCodec& imageCodec();

}  // namespace fieldray
