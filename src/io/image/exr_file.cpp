// EXR encoding through OpenEXR, in the core (exr_file.h says why not OpenImageIO here).
#include "fieldray/io/image/exr_file.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cstring>
#include <exception>

namespace fieldray {
namespace {

/// An OpenEXR output stream into memory: the file's bytes, written then verified on disk by
/// the caller like a PNG's. OpenEXR seeks back to fill in the line-offset table.
class MemoryStream final : public Imf::OStream {
 public:
  explicit MemoryStream(std::vector<unsigned char>& bytes) : OStream("memory"), bytes_(bytes) {}
  void write(const char c[], int n) override {
    if (at_ + std::size_t(n) > bytes_.size()) bytes_.resize(at_ + std::size_t(n));
    std::memcpy(bytes_.data() + at_, c, std::size_t(n));
    at_ += std::size_t(n);
  }
  uint64_t tellp() override { return at_; }
  void seekp(uint64_t pos) override { at_ = std::size_t(pos); }

 private:
  std::vector<unsigned char>& bytes_;
  std::size_t at_ = 0;
};

}  // namespace

std::string encodeExrFile(const ExrLayout& layout, const float* pixels, int threads,
                          std::vector<unsigned char>& file) {
  try {
    Imf::Header header(layout.width, layout.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    // zlib's fastest level: lossless as any, 2 % larger than the default on smoke 512², and the
    // whole render to .exr 1.22–1.23× its PNG instead of 1.29× (best of 9, this machine).
    header.zipCompressionLevel() = 1;
    for (const std::string& name : layout.channelNames)
      header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    for (const auto& [key, value] : layout.strings) header.insert(key, Imf::StringAttribute(value));
    for (const auto& [key, value] : layout.ints) header.insert(key, Imf::IntAttribute(value));
    const std::size_t channels = layout.channelNames.size(), pixel = channels * sizeof(float);
    Imf::FrameBuffer frame;
    char* base = const_cast<char*>(reinterpret_cast<const char*>(pixels));  // OpenEXR reads only
    for (std::size_t c = 0; c < channels; ++c)
      frame.insert(layout.channelNames[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), pixel,
                                                      pixel * std::size_t(layout.width)));
    file.clear();
    MemoryStream stream(file);
    Imf::OutputFile out(stream, header, std::max(1, threads));
    out.setFrameBuffer(frame);
    out.writePixels(layout.height);
  } catch (const std::exception& e) {
    return std::string("cannot encode the EXR file: ") + e.what();
  }
  return "";
}

}  // namespace fieldray
