// The image module (image_codec.h): OpenImageIO behind the ImageCodec interface. This file is
// the only one that includes OpenImageIO; it is built into libfieldray_image.so, which the core
// opens with dlopen on first use. No exception leaves it: each call answers "" or what failed.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <cstring>
#include <exception>

#include "fieldray/build_token.h"
#include "fieldray/io/image/image_codec.h"

namespace fieldray {
namespace {

OIIO::ImageSpec specOf(const CodecImage& image) {
  OIIO::ImageSpec spec(image.width, image.height, image.channels,
                       image.eightBit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  if (!image.channelNames.empty()) {
    spec.channelnames = image.channelNames;
    spec.alpha_channel = -1;  // a channel named "A" is fieldray's opacity, not compositing alpha
  }
  if (!image.compression.empty()) spec.attribute("compression", image.compression);
  for (const auto& [key, value] : image.ints) spec.attribute(key, value);
  for (const auto& [key, value] : image.strings) spec.attribute(key, value);
  return spec;
}

template <class Call>
std::string guarded(Call&& call) {
  try {
    return call();
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown OpenImageIO failure";
  }
}

class OiioCodec final : public ImageCodec {
 public:
  std::string writeVerified(const std::string& file, const std::string& formatPath,
                            const CodecImage& image, const void* pixels) const override {
    return guarded([&]() -> std::string {
      const OIIO::ImageSpec spec = specOf(image);
      auto out = OIIO::ImageOutput::create(formatPath);
      if (!out) return "cannot write this format: " + OIIO::geterror();
      if (!(out->open(file, spec) && out->write_image(spec.format, pixels) && out->close()))
        return "cannot write image: " + out->geterror();
      const std::string unread =
          "the image did not read back whole (disk full or a file-size limit?): ";
      auto in = OIIO::ImageInput::open(file);
      if (!in) return unread + OIIO::geterror();
      // Native, as read() below; sized by the file's own description, which may differ.
      std::vector<unsigned char> back(in->spec().image_bytes(/*native=*/true));
      if (!in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeUnknown, back.data()))
        return unread + in->geterror();
      return "";
    });
  }

  std::string read(const std::string& file, std::size_t maxPixels, CodecImage& image,
                   std::vector<float>& pixels) const override {
    return guarded([&]() -> std::string {
      auto in = OIIO::ImageInput::open(file);
      if (!in) return "cannot read image: " + OIIO::geterror();
      const OIIO::ImageSpec& spec = in->spec();
      if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 ||
          double(spec.width) * spec.height > double(maxPixels))
        return "image size out of range";
      // Only flat images: a volume (a TIFF named .exr, read by its content) would fill depth
      // planes into the buffer below, and deep pixels have no flat layout.
      if (spec.depth != 1 || spec.deep) return "not a flat 2D image (a volume or deep image)";
      image = CodecImage();
      image.width = spec.width;
      image.height = spec.height;
      image.channels = spec.nchannels;
      image.channelNames = spec.channelnames;
      for (const auto& attr : spec.extra_attribs) {
        if (attr.type() == OIIO::TypeDesc::STRING)
          image.strings.emplace_back(attr.name().string(), attr.get_string());
        else if (attr.type() == OIIO::TypeDesc::INT)
          image.ints.emplace_back(attr.name().string(), attr.get_int());
      }
      // Read the file's own pixel types, then convert: a request for another type makes
      // OpenImageIO convert through a buffer of at least 256 scanlines whatever the image's
      // height (ImageInput::read_scanlines), 4 GiB for a 2-line EXR 524290 pixels wide with 8
      // float channels (found by fuzzing). The native read goes straight into this buffer.
      const std::size_t pixelBytes = spec.pixel_bytes(/*native=*/true);
      std::vector<unsigned char> native(std::size_t(spec.width) * spec.height * pixelBytes);
      if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeUnknown, native.data()))
        return "cannot read pixels: " + in->geterror();
      pixels.assign(std::size_t(spec.width) * spec.height * spec.nchannels, 0.0f);
      const OIIO::stride_t floatPixel = OIIO::stride_t(sizeof(float)) * spec.nchannels;
      std::size_t offset = 0;
      for (int c = 0; c < spec.nchannels; ++c) {
        const OIIO::TypeDesc type = spec.channelformat(c);
        if (!OIIO::convert_image(1, spec.width, spec.height, 1, native.data() + offset, type,
                                 OIIO::stride_t(pixelBytes),
                                 OIIO::stride_t(pixelBytes) * spec.width, OIIO::AutoStride,
                                 pixels.data() + c, OIIO::TypeFloat, floatPixel,
                                 floatPixel * spec.width, OIIO::AutoStride))
          return "cannot convert channel " + std::to_string(c) + " from " + type.c_str();
        offset += type.size();
      }
      return "";
    });
  }

  void drawText(float* rgb, int width, int height, const CodecText& text) const override {
    (void)guarded([&]() -> std::string {
      OIIO::ImageBuf buf(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT), rgb);
      using Align = OIIO::ImageBufAlgo::TextAlignX;
      const Align align = text.align < 0    ? Align::Left
                          : text.align == 0 ? Align::Center
                                            : Align::Right;
      // No font found: OpenImageIO draws nothing and says so; an unlabelled image is fine.
      OIIO::ImageBufAlgo::render_text(buf, text.x, text.y, text.text, text.size, text.font,
                                      text.color, align);
      return "";
    });
  }
};

}  // namespace
}  // namespace fieldray

extern "C" __attribute__((visibility("default"))) const fieldray::ImageCodec* fieldray_image_codec(
    const char* buildToken) {
  static const fieldray::OiioCodec codec;  // stateless; lives as long as the loaded module
  return std::strcmp(buildToken, fieldray::kBuildToken) == 0 ? &codec : nullptr;
}
