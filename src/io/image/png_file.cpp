// PNG encoding through libpng, in the core (png_file.h says why not OpenImageIO here).
#include "fieldray/io/image/png_file.h"

#include <png.h>

#include <csetjmp>
#include <cstring>

namespace fieldray {
namespace {

struct PngSink {
  std::vector<unsigned char>* bytes;
  char message[256];
};

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  sink->bytes->insert(sink->bytes->end(), data, data + length);
}

void noFlush(png_structp) {}

void recordError(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
  std::strncpy(sink->message, message, sizeof sink->message - 1);
  png_longjmp(png, 1);
}

void ignoreWarning(png_structp, png_const_charp) {}

/// The libpng calls, in a function whose locals are all trivially destructible: libpng reports
/// errors by longjmp, which must not cross a C++ object with a destructor.
bool encode(PngSink& sink, int width, int height, const unsigned char* rgb, png_text* texts,
            int textCount) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, recordError, ignoreWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_set_write_fn(png, &sink, appendBytes, noFlush);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (textCount > 0) png_set_text(png, info, texts, textCount);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb + 3 * std::size_t(width) * y));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool isAscii(const std::string& s) {
  for (unsigned char c : s)
    if (c >= 0x80) return false;
  return true;
}

}  // namespace

std::string encodePngFile(int width, int height, const unsigned char* rgb,
                          const std::vector<std::pair<std::string, std::string>>& text,
                          std::vector<unsigned char>& file) {
  // tEXt for short ASCII values, zTXt for long ones (a scene's JSON), iTXt for UTF-8.
  std::vector<png_text> texts;
  for (const auto& [key, value] : text) {
    if (key.empty() || key.size() > 79) continue;  // PNG keywords are 1–79 characters
    png_text t{};
    t.key = const_cast<char*>(key.c_str());
    t.text = const_cast<char*>(value.c_str());
    t.text_length = value.size();
    if (!isAscii(value)) {
      t.compression = PNG_ITXT_COMPRESSION_zTXt;
      t.itxt_length = value.size();
      t.text_length = 0;
    } else {
      t.compression = value.size() > 256 ? PNG_TEXT_COMPRESSION_zTXt : PNG_TEXT_COMPRESSION_NONE;
    }
    texts.push_back(t);
  }
  file.clear();
  PngSink sink{&file, {}};
  if (!encode(sink, width, height, rgb, texts.data(), int(texts.size())))
    return std::string("cannot encode a PNG: ") +
           (sink.message[0] ? sink.message : "libpng failed");
  return "";
}

}  // namespace fieldray
