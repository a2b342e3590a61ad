// PNG files through libpng, in the core rather than the image module (image_codec.h): the PNG
// is the most common output, and opening OpenImageIO for it would cost a small render more than
// the render itself (0.2–0.4 s of symbol binding). libpng is already in every process (teem
// links it), so encoding here costs nothing at start-up. Every other format, and reading
// images, stays with OpenImageIO.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace fieldray {

/// The bytes of a PNG file of an 8-bit RGB image (rows top first), with `text` as PNG text
/// chunks (keywords longer than PNG's 79 characters are left out). Returns "" or what failed.
std::string encodePngFile(int width, int height, const unsigned char* rgb,
                          const std::vector<std::pair<std::string, std::string>>& text,
                          std::vector<unsigned char>& file);

}  // namespace fieldray
