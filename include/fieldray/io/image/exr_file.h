// OpenEXR files written through OpenEXR itself, in the core rather than the image module
// (image_codec.h): a render to .exr loaded OpenImageIO's ~250 shared libraries only to hand
// the pixels to OpenEXR, doubling the process (docs/design.md §6, "Start-up"). OpenEXR is
// four small libraries. Property images (.exr) are read here too, so `fieldray color` loads
// none of OpenImageIO; every other format stays with OpenImageIO.
#pragma once

#include <memory>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace fieldray {

/// One float32 channel of an EXR file, read where it lies: value (x, y) at
/// base[(y · width + x) · stride] (stride 1 for a plane, 3 for a channel of interleaved RGB).
struct ExrChannel {
  std::string name;
  const float* base = nullptr;
  std::size_t stride = 1;
};

/// What an EXR file holds: float32 channels, rows top first, ZIP compressed (16 rows a block,
/// as OpenImageIO's "zip", at zlib's fastest level), with string and integer attributes.
struct ExrLayout {
  int width = 0, height = 0;
  std::vector<ExrChannel> channels;
  std::vector<std::pair<std::string, std::string>> strings;
  std::vector<std::pair<std::string, int>> ints;
};

/// Writes the EXR file of `layout`'s channels to `file`, compressed on `threads` threads,
/// reading the channels in place and streaming the blocks to disk (an interleaved copy and the
/// file in memory were 10 MiB of a 512² render's peak). Sets `bytes` to the file's length.
/// Returns "" or what failed.
std::string writeExrFile(const ExrLayout& layout, int threads, const std::string& file,
                         std::uint64_t& bytes);

/// What an EXR file's header says: its size (the data window), its channels in the file's
/// order, its string and integer attributes.
struct ExrImage {
  int width = 0, height = 0;
  std::vector<std::string> channelNames;
  std::vector<std::pair<std::string, std::string>> strings;
  std::vector<std::pair<std::string, int>> ints;
};

/// One EXR file open for reading: its header, then the channels wanted. One open for both,
/// so that the pixels are those of the header checked (a file renamed over it between two
/// opens could be wider than the planes).
class ExrReader {
 public:
  ExrReader();
  ~ExrReader();
  /// The file starts with OpenEXR's magic number.
  static bool isExr(const std::string& file);
  /// Opens `file` (its first part) and reads its header; refuses more than `maxPixels` and
  /// subsampled channels. Returns "" or what failed.
  std::string open(const std::string& file, std::size_t maxPixels);
  const ExrImage& header() const { return header_; }
  /// Reads the top `rows` rows of the named channels (any channel type, as float32), each
  /// into its plane (header().width × rows floats, row-major), decompressing on as many
  /// threads as TBB may use; the file's other channels are not copied. Returns "" or what
  /// failed.
  std::string readChannels(int rows, const std::vector<std::pair<std::string, float*>>& planes);

 private:
  struct Open;
  std::unique_ptr<Open> open_;
  ExrImage header_;
};

}  // namespace fieldray
